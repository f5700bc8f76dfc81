#!/usr/bin/env python3
"""Runs every workload for somrl and for each anchor in the same run, alternating, several times,
and writes target/compare/results.json and a table of medians and ratios (benches/compare/run
sets up what it needs and calls this).

    python compare.py REPS
    python compare.py gate-check ROUNDS [somrl] [minisom]   (see gate_check)
"""
import json
import os
import platform
import statistics
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(ROOT, "target", "compare")
DATA = os.path.join(OUT, "data")
SOMRL = os.path.join(ROOT, "target", "release-lto", "compare_somrl")
RUREL = os.path.join(ROOT, "benches", "compare", "rurel-bench", "target", "release", "rurel-bench")
PY = sys.executable
ANCHORS = os.path.join(ROOT, "benches", "compare", "anchors.py")
ANCHORS_VSAM = os.path.join(ROOT, "benches", "compare", "anchors_vsam.py")
# Older OpenBLAS builds need these on some CPUs; they slow a current NumPy, so the anchors run
# without them (and only the anchors: nothing else here uses OpenBLAS).
PY_ENV = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}

ONLINE_STEPS = 10_000
EPOCHS = 10
UPDATES = 10_000_000
GYM_UPDATES = 200_000
FRAMES = 20_000
VSAM_STEPS = 10_000
VSAM_PY_STEPS = 2_000
# Steps of the VSAM loop whose frames, features and winners both sides write and compare.
VSAM_CHECK_STEPS = "1000"
# Each command runs its workload twice in one process and only the second run counts: the first
# warms caches, branch predictors and the core's clock alike for every implementation (on this
# shared VM a cold first run of a 50 ms workload measured up to a third slower).
REPS = "2"


# The online workloads run on a core the host is not sharing. On this VM an online round took
# either about 3.8 us a step or about 6 us, for somrl and MiniSom alike: the host puts other
# work on the hyperthread beside a vCPU for tens of ms to seconds at a time, which slows a
# register-only loop on that vCPU by up to half while nothing in the guest changes
# (docs/benchmarks.md, "Why online rounds were bimodal"). So each command of these workloads
# runs pinned to a vCPU on which `compare_somrl core-probe` reads at least GATE of the best it
# read this run (waiting up to GATE_WAIT_S for one), and is told that threshold
# (SOMRL_CORE_GATE): each side starts each of its rounds when the probe reads at least that
# (waiting up to 2 s), probes again after it, and runs again a round the host shared (at most
# 5 times for somrl, 3 for MiniSom, the last kept); a command
# whose counted round was still shared runs again (at most COMMAND_ATTEMPTS times in all); the
# gate is off after GATE_BUDGET_S. GATE is tight because a partly shared core read 13.5-13.9
# additions a ns where an unshared one read 14.0-14.6, and such rounds took 4.2-4.8 us a step
# against 3.8-4.0. The probes and attempts are written to results.json.
GATED = {"som_online"}
GATE = 0.95
GATE_WAIT_S = 20.0
COMMAND_ATTEMPTS = 2
# After this much time in gated commands the gate is off for the rest of the run (a host busy
# for minutes would otherwise make the run long); the rounds after it are marked.
GATE_BUDGET_S = 90.0


def pinned(cpu):
    return None if cpu is None else (lambda: os.sched_setaffinity(0, {cpu}))


class CoreGate:
    def __init__(self):
        self.cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_setaffinity") else []
        self.best = 0.0
        self.spent = 0.0
        # The best the cores give now, as a reference: 1 s of probes on each vCPU.
        for _ in range(10):
            for cpu in self.cpus:
                self.probe(cpu)
            time.sleep(0.1)

    def probe(self, cpu):
        v = run([SOMRL, "core-probe"], cpu=cpu)["adds_per_ns"]
        self.best = max(self.best, v)
        return v

    def free_cpu(self):
        """A vCPU whose core is unshared now (waiting up to GATE_WAIT_S), and the wait."""
        t0 = time.monotonic()
        while True:
            for cpu in self.cpus:
                if self.probe(cpu) >= GATE * self.best or time.monotonic() - t0 > GATE_WAIT_S:
                    return cpu, time.monotonic() - t0
            time.sleep(0.05)

    def run(self, cmd, env):
        """`run(cmd, env)` gated as above, and what it reported of the core. A command whose
        counted (last) round was still shared after its attempts runs again, at most
        COMMAND_ATTEMPTS times in all."""
        if not self.cpus or self.spent > GATE_BUDGET_S:
            return run(cmd, env), {"gate": None}
        t0 = time.monotonic()
        waited = 0.0
        for command in range(1, COMMAND_ATTEMPTS + 1):
            cpu, wait = self.free_cpu()
            waited += wait
            gate = GATE * self.best
            value = run(cmd, dict(env if env is not None else os.environ,
                                  SOMRL_CORE_GATE=str(gate), SOMRL_CORE_PROBE=SOMRL), cpu)
            probes = value.get("probes", [])
            self.best = max([self.best] + [p for pair in probes for p in pair])
            shared = bool(probes) and min(probes[-1]) < gate
            if not shared:
                break
        self.spent += time.monotonic() - t0
        core = {"cpu": cpu, "wait_s": round(waited, 3), "gate": gate, "commands": command,
                "attempts": value.get("attempts"), "probes": probes, "shared": shared}
        return value, core


def run(cmd, env=None, cpu=None):
    res = subprocess.run(cmd, capture_output=True, text=True, env=env, preexec_fn=pinned(cpu))
    if res.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{res.stderr}")
    return json.loads(res.stdout.strip().splitlines()[-1])


# workload -> implementation -> command (one repetition), value key
WORKLOADS = {
    "som_online": {
        "somrl": ([SOMRL, "som-online", DATA, str(ONLINE_STEPS), REPS], "median_s", None),
        "minisom": ([PY, ANCHORS, "minisom-online", DATA, str(ONLINE_STEPS), REPS], "median_s", PY_ENV),
    },
    "som_batch": {
        "somrl": ([SOMRL, "som-batch", DATA, str(EPOCHS), REPS, "2"], "median_s", None),
        "somoclu": ([PY, ANCHORS, "somoclu-batch", DATA, str(EPOCHS), REPS], "median_s", PY_ENV),
        "numpy_voronoi": ([PY, ANCHORS, "numpy-batch", DATA, str(EPOCHS), REPS], "median_s", PY_ENV),
        "blas_floor": ([PY, ANCHORS, "blas-floor", DATA, str(EPOCHS), REPS], "median_s", PY_ENV),
    },
    "qlearn_grid": {
        "somrl": ([SOMRL, "qlearn", str(UPDATES), REPS], "per_s", None),
        "rurel": ([RUREL, str(UPDATES), REPS], "per_s", None),
        "gymnasium_numpy": ([PY, ANCHORS, "gym-qlearn", DATA, str(GYM_UPDATES), REPS], "per_s", PY_ENV),
    },
    "camera": {
        "somrl": ([SOMRL, "camera", str(FRAMES), REPS], "per_s", None),
    },
    "vsam_loop": {
        "somrl": ([SOMRL, "vsam-loop", DATA, str(VSAM_STEPS), REPS], "median_s", None),
        "numpy_minisom": ([PY, ANCHORS_VSAM, "loop", DATA, str(VSAM_PY_STEPS), REPS], "median_s", PY_ENV),
    },
}


def gate_check(rounds, impls):
    """`compare.py gate-check ROUNDS [IMPL...]`: the online workload's commands of `impls`
    (default all) run ungated and gated in turn, ROUNDS times; prints each side's rounds, spread
    (slowest / fastest) and the ratios of medians. (The data must exist: run compare.py once.)"""
    gate = CoreGate()
    spec = {k: v for k, v in WORKLOADS["som_online"].items() if not impls or k in impls}
    runs = {(mode, impl): [] for mode in ("ungated", "gated") for impl in spec}
    spent = dict.fromkeys(runs, 0.0)
    for _ in range(rounds):
        for mode in ("ungated", "gated"):
            for impl, (cmd, _, env) in spec.items():
                t = time.monotonic()
                value = gate.run(cmd, env)[0] if mode == "gated" else run(cmd, env)
                spent[mode, impl] += time.monotonic() - t
                runs[mode, impl].append(value["runs"][-1])
                # A pause, so that a check run under SCHED_FIFO leaves the kernel the 5% of
                # each second that its real-time throttling would otherwise take mid-round.
                time.sleep(0.3)
    for (mode, impl), vals in runs.items():
        print(f"{mode:8s} {impl:8s} median {statistics.median(vals) * 1e6:.2f} us, slowest / fastest "
              f"{max(vals) / min(vals):.2f}, {spent[mode, impl] / rounds:.2f} s a command: "
              + " ".join(f"{v * 1e6:.2f}" for v in vals))
    for mode in ("ungated", "gated"):
        if (mode, "somrl") in runs and (mode, "minisom") in runs:
            ratio = statistics.median(runs[mode, "minisom"]) / statistics.median(runs[mode, "somrl"])
            print(f"{mode}: MiniSom / somrl, medians: {ratio:.1f}x")


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "gate-check":
        return gate_check(int(sys.argv[2]), sys.argv[3:])
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    os.makedirs(OUT, exist_ok=True)
    run([SOMRL, "write-data", DATA])
    run([SOMRL, "vsam-write", DATA])
    run([SOMRL, "vsam-check", DATA, VSAM_CHECK_STEPS])
    vsam_agreement = run([PY, ANCHORS_VSAM, "check", DATA, VSAM_CHECK_STEPS], PY_ENV)
    print(f"  vsam_loop agreement (somrl vs NumPy + MiniSom): {json.dumps(vsam_agreement)}", flush=True)
    if vsam_agreement["winners_equal"] != vsam_agreement["winners_compared"] or not vsam_agreement["transition_counts_equal"]:
        print("  WARNING: the two VSAM loops disagree (see the agreement above)", flush=True)
    results = {}
    gate = CoreGate()
    for name, impls in WORKLOADS.items():
        runs = {k: [] for k in impls}
        cores = {k: [] for k in impls}
        for r in range(reps):
            # Alternate: every implementation once per round, so drifts of a shared machine
            # affect all of them alike.
            for impl, (cmd, key, env) in impls.items():
                value, core = gate.run(cmd, env) if name in GATED else (run(cmd, env), None)
                runs[impl].append(value["runs"][-1])
                note = ""
                if core is not None and core["gate"] is None:
                    cores[impl].append(core)
                    note = "  (gate off: its time budget is spent)"
                elif core is not None:
                    cores[impl].append(core)
                    b, a = core["probes"][-1] if core["probes"] else (float("nan"), float("nan"))
                    note = (f"  (cpu {core['cpu']}, attempts {core['attempts']} in {core['commands']} command(s), "
                            f"core probe {b:.1f}/{a:.1f}, gate {core['gate']:.1f}{', shared' if core['shared'] else ''})")
                print(f"  {name:<12} round {r + 1}/{reps} {impl:<16} {runs[impl][-1]:.6g}{note}", flush=True)
        entry = {}
        key_of = {impl: spec[1] for impl, spec in impls.items()}
        for impl, vals in runs.items():
            entry[impl] = {key_of[impl]: statistics.median(vals), "runs": vals}
            if cores[impl]:
                entry[impl]["core_probes"] = cores[impl]
                entry[impl]["slowest_over_fastest"] = max(vals) / min(vals)
        ratios = {}
        s = entry["somrl"]
        for impl in impls:
            if impl == "somrl":
                continue
            a = entry[impl]
            if "median_s" in s:
                ratios[impl] = a["median_s"] / s["median_s"]  # anchor time / somrl time
            else:
                ratios[impl] = s["per_s"] / a["per_s"]  # somrl throughput / anchor throughput
        entry["ratios"] = ratios
        results[name] = entry
    sweep = subprocess.run([SOMRL, "sweep", DATA], capture_output=True, text=True, check=True).stdout
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, {platform.platform()}"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
        machine = f"{model}, {os.cpu_count()} cores, {platform.platform()}"
    except (OSError, StopIteration):
        pass
    doc = {"machine": machine, "reps": reps, "workloads": results, "sweep": json.loads(sweep), "vsam_agreement": vsam_agreement}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(doc, f, indent=2)
    print(f"\nmachine: {machine}; {reps} alternating rounds; medians\n")
    print("| workload | implementation | median | speed-up of somrl |")
    print("|---|---|---|---|")
    for name, entry in results.items():
        for impl, v in entry.items():
            if impl == "ratios":
                continue
            val = f"{v['median_s'] * 1e3:.3f} ms" if "median_s" in v else f"{v['per_s']:,.0f} /s"
            ratio = "" if impl == "somrl" else f"{entry['ratios'][impl]:.1f}x"
            print(f"| {name} | {impl} | {val} | {ratio} |")
    for name, entry in results.items():
        for impl, v in entry.items():
            if impl != "ratios" and "slowest_over_fastest" in v:
                shared = sum(1 for c in v["core_probes"] if c.get("shared") or c["gate"] is None)
                print(f"{name} {impl}: slowest round / fastest {v['slowest_over_fastest']:.2f}; "
                      f"{shared} of {len(v['runs'])} rounds on a shared core or ungated")
    plot(doc)


def plot(doc):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot")
        return
    sweep = doc["sweep"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for threads, style in [(1, "o-"), (2, "s-")]:
        by_n = [r for r in sweep if r["threads"] == threads and r["leg"] == "samples"]
        axes[0].plot([r["samples"] for r in by_n], [r["epoch_s"] * 1e3 for r in by_n], style, label=f"somrl, {threads} thread(s)")
        by_u = [r for r in sweep if r["threads"] == threads and r["leg"] == "units"]
        axes[1].plot([r["units"] for r in by_u], [r["epoch_s"] * 1e3 for r in by_u], style, label=f"somrl, {threads} thread(s)")
    floor = doc["workloads"]["som_batch"]["blas_floor"]["median_s"] / EPOCHS * 1e3
    axes[0].plot([10000], [floor], "k*", markersize=12, label="BLAS floor (10,000 x 400)")
    axes[1].plot([400], [floor], "k*", markersize=12, label="BLAS floor (10,000 x 400)")
    axes[0].set(xlabel="samples (20 x 20 map, 100 dims)", ylabel="batch epoch (ms)", title="Batch epoch against samples")
    axes[1].set(xlabel="units (10,000 samples, 100 dims)", ylabel="batch epoch (ms)", title="Batch epoch against units")
    for a in axes:
        a.grid(alpha=0.3)
        a.legend()
    fig.tight_layout()
    path = os.path.join(OUT, "batch_scaling.png")
    fig.savefig(path, dpi=110)
    print(f"plot: {path}")


if __name__ == "__main__":
    main()
