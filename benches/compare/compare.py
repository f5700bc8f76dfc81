#!/usr/bin/env python3
"""Runs every workload for somrl and for each anchor in the same run, alternating, several times,
and writes target/compare/results.json and a table of medians and ratios (benches/compare/run
sets up what it needs and calls this).

    python compare.py REPS
    python compare.py gate-check ROUNDS [somrl] [minisom]   (see gate_check)
"""
import importlib.metadata
import json
import os
import platform
import statistics
import subprocess
import sys
import time

import report

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(ROOT, "target", "compare")
DATA = os.path.join(OUT, "data")
# The large workload (60,000 MNIST-shaped 784-d images, a 30 x 30 map) and the 100-d data of the
# nearest-unit search (100,000 samples, the 20 x 20 map): `compare_somrl write-large OUT`.
LARGE = os.path.join(OUT, "large")
NN100 = os.path.join(OUT, "nn100")


def target_dir(manifest):
    """Where cargo puts the builds of the workspace of `manifest` (CARGO_TARGET_DIR or the
    workspace's target/, as cargo itself decides)."""
    res = subprocess.run(["cargo", "metadata", "--format-version", "1", "--no-deps", "--manifest-path", manifest],
                         capture_output=True, text=True, cwd=ROOT)
    if res.returncode == 0:
        return json.loads(res.stdout)["target_directory"]
    return os.path.join(os.path.dirname(manifest), "target")


SOMRL = os.path.join(target_dir(os.path.join(ROOT, "Cargo.toml")), "release-lto", "compare_somrl")
RUREL_MANIFEST = os.path.join(ROOT, "benches", "compare", "rurel-bench", "Cargo.toml")
RUREL = os.path.join(target_dir(RUREL_MANIFEST), "release", "rurel-bench")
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
# The large workload: one batch epoch (somoclu takes about a minute for it) and 500 online steps
# (MiniSom takes several ms a step on a 30 x 30 map of 784-d weights).
LARGE_EPOCHS = 1
LARGE_ONLINE_STEPS = 500
# Each command runs its workload twice in one process and only the second run counts: the first
# warms caches, branch predictors and the core's clock alike for every implementation (on this
# shared VM a cold first run of a 50 ms workload measured up to a third slower).
REPS = "2"
# A large batch epoch runs for seconds (somoclu's for a minute): once, for every side alike.
REPS_LARGE = "1"
# Batch epochs of the memory run: from the second epoch on the peak is about 10 MiB higher than
# after one (measured: 231 MiB after 1 epoch, 242 MiB after 2, 3 or 5 with 2 threads).
MEMORY_EPOCHS = 3
# The rows of a distance block of the batch winners (CHUNK in crates/som-core/src/gemm_winners.rs):
# the memory baseline is the data, the codebook and one block of f32 distances.
DISTANCE_BLOCK_ROWS = 256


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


def threads_env(threads):
    """The anchors' environment with their BLAS (NumPy's OpenBLAS, faiss's OpenMP) held to
    `threads` threads: set before the child imports either."""
    env = dict(PY_ENV)
    env.update(OPENBLAS_NUM_THREADS=str(threads), OMP_NUM_THREADS=str(threads))
    return env


def at_least(x):
    return (f">= {x:g}x", lambda r: r >= x)


def within_floor(x):
    # The ratio is the floor's time over somrl's; the target bounds somrl's over the floor's.
    return (f"within {x:g}x the floor", lambda r: 1 / r <= x)


def workloads(reps):
    """workload -> rounds, and implementation -> command (one repetition), value key, environment;
    and implementation -> the issue's target for somrl's speed-up over it (text, test)."""
    # The large workloads run a third as many rounds as the small ones at most, fewer for 9:
    # somoclu alone takes about a minute a round there, and the whole run stays under 10 minutes.
    large_rounds = max(1, -(-reps // 5))
    w = {
        "som_online": (reps, {
            "somrl": ([SOMRL, "som-online", DATA, str(ONLINE_STEPS), REPS], "median_s", None),
            "minisom": ([PY, ANCHORS, "minisom-online", DATA, str(ONLINE_STEPS), REPS], "median_s", PY_ENV),
        }, {"minisom": at_least(30)}),
        "som_batch": (reps, {
            "somrl": ([SOMRL, "som-batch", DATA, str(EPOCHS), REPS, "2"], "median_s", None),
            "somoclu": ([PY, ANCHORS, "somoclu-batch", DATA, str(EPOCHS), REPS], "median_s", PY_ENV),
            "numpy_voronoi": ([PY, ANCHORS, "numpy-batch", DATA, str(EPOCHS), REPS], "median_s", PY_ENV),
            "blas_floor": ([PY, ANCHORS, "blas-floor", DATA, str(EPOCHS), REPS], "median_s", PY_ENV),
        }, {"somoclu": at_least(20), "numpy_voronoi": at_least(2), "blas_floor": within_floor(1.6)}),
        "qlearn_grid": (reps, {
            "somrl": ([SOMRL, "qlearn", str(UPDATES), REPS], "per_s", None),
            "rurel": ([RUREL, str(UPDATES), REPS], "per_s", None),
            "gymnasium_numpy": ([PY, ANCHORS, "gym-qlearn", DATA, str(GYM_UPDATES), REPS], "per_s", PY_ENV),
        }, {"rurel": at_least(7), "gymnasium_numpy": at_least(300)}),
        "camera": (reps, {
            "somrl": ([SOMRL, "camera", str(FRAMES), REPS], "per_s", None),
        }, {}),
        "vsam_loop": (reps, {
            "somrl": ([SOMRL, "vsam-loop", DATA, str(VSAM_STEPS), REPS], "median_s", None),
            "numpy_minisom": ([PY, ANCHORS_VSAM, "loop", DATA, str(VSAM_PY_STEPS), REPS], "median_s", PY_ENV),
        }, {"numpy_minisom": at_least(50)}),
        "som_batch_large": (large_rounds, {
            "somrl": ([SOMRL, "som-batch", LARGE, str(LARGE_EPOCHS), REPS_LARGE, "2"], "median_s", None),
            "somoclu": ([PY, ANCHORS, "somoclu-batch", LARGE, str(LARGE_EPOCHS), REPS_LARGE], "median_s", PY_ENV),
            "numpy_voronoi": ([PY, ANCHORS, "numpy-batch", LARGE, str(LARGE_EPOCHS), REPS_LARGE], "median_s", PY_ENV),
            "blas_floor": ([PY, ANCHORS, "blas-floor", LARGE, str(LARGE_EPOCHS), REPS_LARGE], "median_s", PY_ENV),
        }, {"somoclu": at_least(20), "numpy_voronoi": at_least(2), "blas_floor": within_floor(1.6)}),
        "som_online_large": (large_rounds, {
            "somrl": ([SOMRL, "som-online", LARGE, str(LARGE_ONLINE_STEPS), REPS], "median_s", None),
            "minisom": ([PY, ANCHORS, "minisom-online", LARGE, str(LARGE_ONLINE_STEPS), REPS], "median_s", PY_ENV),
        }, {"minisom": at_least(30)}),
    }
    # Nearest-unit search (as many rounds as the large workloads: 12 processes a round, each
    # loading its data): somrl's quantize_all in a rayon pool of t threads, faiss's exact
    # IndexFlatL2 (k = 1) and NumPy with t BLAS threads.
    for tag, d in (("d100", NN100), ("d784", LARGE)):
        for t in (1, 2):
            w[f"quantize_{tag}_t{t}"] = (large_rounds, {
                "somrl": ([SOMRL, "quantize", d, str(t), REPS], "median_s", None),
                "faiss": ([PY, ANCHORS, "faiss-quantize", d, str(t), REPS], "median_s", threads_env(t)),
                "numpy": ([PY, ANCHORS, "numpy-quantize", d, str(t), REPS], "median_s", threads_env(t)),
            }, {"faiss": at_least(1)})
    return w


def timed(seconds, part, f, *args, **kwargs):
    """Runs f(*args, **kwargs) and adds its wall time to seconds[part]."""
    t = time.perf_counter()
    value = f(*args, **kwargs)
    seconds[part] = seconds.get(part, 0.0) + time.perf_counter() - t
    print(f"  [{part}: {seconds[part]:.1f} s]", flush=True)
    return value


def write_large(seconds):
    """Writes the large data unless the files are newer than the binary that wrote them (the
    data are the same bits every time from the same program: drawing, the PCA and training
    took 5.8 s at a load average of 3.5 on the 2-core VM)."""
    metas = [os.path.join(d, "meta.json") for d in (LARGE, NN100)]
    if all(os.path.exists(m) and os.path.getmtime(m) > os.path.getmtime(SOMRL) for m in metas):
        print("  large data: up to date", flush=True)
        return
    timed(seconds, "write-large", run_plain, [SOMRL, "write-large", OUT])


def run_plain(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def rounds_of(name, rounds, impls, gate):
    runs = {k: [] for k in impls}
    cores = {k: [] for k in impls}
    for r in range(rounds):
        # Alternate: every implementation once per round, so drifts of a shared machine
        # affect all of them alike.
        for impl, (cmd, key, env) in impls.items():
            value, core = gate().run(cmd, env) if name in GATED else (run(cmd, env), None)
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
            print(f"  {name:<18} round {r + 1}/{rounds} {impl:<16} {runs[impl][-1]:.6g}{note}", flush=True)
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
    entry["rounds"] = rounds
    return entry


def peak_memory():
    """somrl's peak resident memory over a whole batch training of the large data (MEMORY_EPOCHS
    epochs, 2 threads, its own process: VmHWM at the end) against the data, the codebook and one block of
    the winners' f32 distances."""
    with open(os.path.join(LARGE, "meta.json")) as f:
        m = json.load(f)
    units = m["rows"] * m["cols"]
    parts = {
        "data_bytes": m["samples"] * m["dim"] * 4,
        "codebook_bytes": units * m["dim"] * 4,
        "distance_block_bytes": DISTANCE_BLOCK_ROWS * units * 4,
    }
    value = run([SOMRL, "som-batch", LARGE, str(MEMORY_EPOCHS), "1", "2"])
    baseline = sum(parts.values())
    peak = value["peak_rss_bytes"]
    return {**parts, "epochs": MEMORY_EPOCHS, "threads": 2, "baseline_bytes": baseline,
            "peak_rss_bytes": peak, "ratio": peak / baseline,
            "target": "within 1.3x", "met": peak / baseline <= 1.3}


def check_winners():
    """somrl's winners (and NumPy's) against faiss's, each nearest-unit data set: disagreements,
    and among them exact ties and true mistakes (the exact distances decide)."""
    checks = {}
    for tag, d in (("d100", NN100), ("d784", LARGE)):
        c = run([PY, ANCHORS, "check-winners", d], PY_ENV)
        # Same winners for every thread count, and no unit farther than faiss's.
        somrl = {k: v for k, v in c["sides"].items() if k.startswith("somrl")}
        c["somrl_mistakes"] = sum(v["side_farther"] for v in somrl.values())
        c["met"] = c["somrl_mistakes"] == 0 and c["somrl_threads_agree"]
        checks[tag] = c
        for side, v in c["sides"].items():
            print(f"  winners {tag}: {side} against faiss_t1: {v['disagree']} of {c['samples']} differ "
                  f"({v['ties']} exact ties, {v['side_farther']} {side} farther, {v['faiss_farther']} faiss farther)",
                  flush=True)
        print(f"  winners {tag}: somrl the same with 1 and 2 threads: {c['somrl_threads_agree']}", flush=True)
    return checks


def gate_check(rounds, impls):
    """`compare.py gate-check ROUNDS [IMPL...]`: the online workload's commands of `impls`
    (default all) run ungated and gated in turn, ROUNDS times; prints each side's rounds, spread
    (slowest / fastest) and the ratios of medians. (The data must exist: run compare.py once.)"""
    gate = CoreGate()
    spec = {k: v for k, v in workloads(1)["som_online"][1].items() if not impls or k in impls}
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
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    os.makedirs(OUT, exist_ok=True)
    load_before = os.getloadavg()
    seconds = {}
    timed(seconds, "write-data", run_plain, [SOMRL, "write-data", DATA])
    write_large(seconds)
    timed(seconds, "vsam-write", run_plain, [SOMRL, "vsam-write", DATA])
    timed(seconds, "vsam-check", run_plain, [SOMRL, "vsam-check", DATA, VSAM_CHECK_STEPS])
    vsam_agreement = timed(seconds, "vsam-check", run, [PY, ANCHORS_VSAM, "check", DATA, VSAM_CHECK_STEPS], PY_ENV)
    print(f"  vsam_loop agreement (somrl vs NumPy + MiniSom): {json.dumps(vsam_agreement)}", flush=True)
    if vsam_agreement["winners_equal"] != vsam_agreement["winners_compared"] or not vsam_agreement["transition_counts_equal"]:
        print("  WARNING: the two VSAM loops disagree (see the agreement above)", flush=True)
    results = {}
    targets = {}
    core_gate = []

    def gate():
        # Made on first use: its calibration takes about a second of probes.
        if not core_gate:
            core_gate.append(CoreGate())
        return core_gate[0]

    for name, (rounds, impls, target) in workloads(reps).items():
        results[name] = timed(seconds, name, rounds_of, name, rounds, impls, gate)
        targets[name] = target
    memory = timed(seconds, "memory", peak_memory)
    winners = timed(seconds, "winner checks", check_winners)
    sweep = timed(seconds, "sweep", subprocess.run, [SOMRL, "sweep", DATA], capture_output=True, text=True, check=True).stdout
    size_sweep = timed(seconds, "size sweep", subprocess.run, [SOMRL, "size-sweep"], capture_output=True, text=True, check=True).stdout
    for name, target in targets.items():
        for impl, (text, test) in target.items():
            results[name].setdefault("targets", {})[impl] = {"target": text, "met": bool(test(results[name]["ratios"][impl]))}
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, {platform.platform()}"
    try:
        with open("/proc/cpuinfo") as f:
            model = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
        machine = f"{model}, {os.cpu_count()} cores, {platform.platform()}"
    except (OSError, StopIteration):
        pass
    versions = {}
    for package in ("numpy", "minisom", "somoclu", "faiss-cpu", "gymnasium"):
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            pass
    load = {"before": load_before, "after": os.getloadavg()}
    doc = {"machine": machine, "versions": versions, "load_average_1_5_15_min": load, "reps": reps, "workloads": results, "peak_memory_large": memory,
           "winner_checks": winners, "sweep": json.loads(sweep), "size_sweep": json.loads(size_sweep), "seconds": seconds, "vsam_agreement": vsam_agreement}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(doc, f, indent=2)
    print()
    # The same table as report.py prints from results.json (docs/benchmarks.md's).
    report.print_report(doc)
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
    # Cost against map size and dimension (compare_somrl size-sweep: 10,000 samples), with the
    # large workload's epoch (60,000 samples) scaled to 10,000 for reference.
    rows = doc["size_sweep"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for threads, ax in [(1, axes[0]), (2, axes[1])]:
        for dim, style in zip(sorted({r["dim"] for r in rows}), ["o-", "s-", "^-", "D-"]):
            pts = sorted((r["units"], r["epoch_s"]) for r in rows if r["dim"] == dim and r["threads"] == threads)
            ax.plot([u for u, _ in pts], [t * 1e3 for _, t in pts], style, label=f"{dim}-d")
        ax.set(xlabel="units (10,000 samples)", ylabel="batch epoch (ms)", xscale="log", yscale="log",
               title=f"Batch epoch against map size and dimension, {threads} thread(s)")
        ax.grid(alpha=0.3, which="both")
    large = doc["workloads"].get("som_batch_large", {}).get("somrl")
    if large:
        axes[1].plot([900], [large["median_s"] / LARGE_EPOCHS * 1e3 / 6], "k*", markersize=12,
                     label="MNIST-shaped 784-d, 30 x 30 (60,000 samples) / 6")
    for a in axes:
        a.legend()
    fig.tight_layout()
    path = os.path.join(OUT, "batch_size_dim.png")
    fig.savefig(path, dpi=110)
    print(f"plot: {path}")


if __name__ == "__main__":
    main()
