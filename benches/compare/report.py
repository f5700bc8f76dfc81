#!/usr/bin/env python3
"""The table of docs/benchmarks.md from a run's results (target/compare/results.json, written by
benches/compare/run): each workload's median, the spread of its rounds (fastest-slowest), somrl's
speed-up over each anchor and the issue's target.

    python benches/compare/report.py [results.json]
"""
import json
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def fmt(v, key):
    if key == "median_s":
        return f"{v * 1e3:,.3f} ms" if v >= 1e-3 else f"{v * 1e6:,.2f} us"
    return f"{v / 1e6:,.2f} M/s" if v >= 1e6 else f"{v / 1e3:,.1f} k/s"


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "compare", "results.json")
    with open(path) as f:
        print_report(json.load(f))


def print_report(doc):
    """Prints the table of a run's results (what compare.py wrote to results.json)."""
    load = doc.get("load_average_1_5_15_min", {})
    print(f"machine: {doc['machine']}; load average (1, 5, 15 min) before "
          f"{', '.join(f'{x:.2f}' for x in load.get('before', []))}, after {', '.join(f'{x:.2f}' for x in load.get('after', []))}")
    print()
    print("| workload | implementation | median (rounds) | fastest - slowest | somrl speed-up | target |")
    print("|---|---|---|---|---|---|")
    for name, entry in doc["workloads"].items():
        for impl, v in entry.items():
            if impl in ("ratios", "targets", "rounds"):
                continue
            key = "median_s" if "median_s" in v else "per_s"
            runs = v["runs"]
            spread = f"{fmt(min(runs), key)} - {fmt(max(runs), key)}"
            if key == "per_s":
                spread = f"{fmt(max(runs), key)} - {fmt(min(runs), key)}"
            ratio = ""
            if impl != "somrl":
                r = entry["ratios"][impl]
                ratio = f"takes {1 / r:.2f}x the floor" if impl == "blas_floor" else f"{r:.2f}x"
            t = entry.get("targets", {}).get(impl)
            status = f"{t['target']}: {'met' if t['met'] else '**not met**'}" if t else ""
            print(f"| {name} | {impl} | {fmt(v[key], key)} ({len(runs)}) | {spread} | {ratio} | {status} |")
    m = doc["peak_memory_large"]
    mib = 1 << 20
    print(f"| som_batch_large, peak memory | somrl, {m['epochs']} epochs, {m['threads']} threads | "
          f"{m['peak_rss_bytes'] / mib:.1f} MiB | | {m['ratio']:.2f}x data + codebook + one block of scores "
          f"({m['baseline_bytes'] / mib:.1f} MiB) | within 1.3x: {'met' if m['met'] else '**not met**'} |")
    for tag, c in doc["winner_checks"].items():
        print(f"| quantize_{tag}, winners | somrl | {c['somrl_mistakes']} farther than faiss's, of {c['samples']} | | | "
              f"no mistakes: {'met' if c['met'] else '**not met**'} |")
    print()
    for name, entry in doc["workloads"].items():
        for impl, v in entry.items():
            if isinstance(v, dict) and "core_probes" in v:
                shared = sum(1 for c in v["core_probes"] if c.get("shared") or c["gate"] is None)
                print(f"- {name}, {impl}: slowest round / fastest {v['slowest_over_fastest']:.2f}; "
                      f"{shared} of {len(v['runs'])} rounds on a shared core or ungated")
    print("- seconds per part: " + ", ".join(f"{k} {v:.1f}" for k, v in doc["seconds"].items()))


if __name__ == "__main__":
    main()
