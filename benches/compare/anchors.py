#!/usr/bin/env python3
"""The other libraries' side of the comparison (benches/compare/run).

Each workload reads the data and initial weights that `compare_somrl write-data` (or
`write-large`) wrote, in the shape DIR/meta.json gives, runs once or a few times, and prints its
timing as JSON: {"median_s": ..., "runs": [...]} or {"per_s": ..., "runs": [...]}. The thread
count of NumPy's and faiss's BLAS is what the environment sets (compare.py sets
OPENBLAS_NUM_THREADS and OMP_NUM_THREADS for the nearest-unit search).

    python anchors.py WORKLOAD DIR ARGS...
"""
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np


def meta(d):
    with open(f"{d}/meta.json") as f:
        return json.load(f)


def load(d, weights="weights.f32"):
    """The data (samples x dim) and a map's weights (rows x cols x dim) as f32."""
    m = meta(d)
    data = np.fromfile(f"{d}/data.f32", dtype="<f4").reshape(m["samples"], m["dim"])
    w = np.fromfile(f"{d}/{weights}", dtype="<f4").reshape(m["rows"], m["cols"], m["dim"])
    return data, w


def out(key, runs):
    print(json.dumps({key: statistics.median(runs), "runs": runs}))


def core_probe():
    """`compare_somrl core-probe` (SOMRL_CORE_PROBE names it) on this process's CPU."""
    res = subprocess.run([os.environ["SOMRL_CORE_PROBE"], "core-probe"], capture_output=True, text=True, check=True)
    return json.loads(res.stdout)["adds_per_ns"]


def wait_for_core(gate):
    """core_probe() every 20 ms until it reads at least `gate` or 2 s have passed; its last reading."""
    t = time.monotonic()
    while True:
        v = core_probe()
        if v >= gate or time.monotonic() - t > 2.0:
            return v
        time.sleep(0.02)


def gated(round_s, reps):
    """`round_s()` `reps` times; with SOMRL_CORE_GATE set (compare.py sets it), as the somrl side
    does: each round starts when the core probe reads at least that (waiting up to 2 s) and
    counts only if it still does just after it, else it runs again, at most GATE_ATTEMPTS times
    (the last kept)."""
    gate = os.environ.get("SOMRL_CORE_GATE")
    if not gate:
        return {"runs": [round_s() for _ in range(reps)]}
    gate = float(gate)
    runs, attempts, probes = [], [], []
    for _ in range(reps):
        for attempt in range(1, GATE_ATTEMPTS + 1):
            before = wait_for_core(gate)
            s = round_s()
            after = core_probe()
            if (before >= gate and after >= gate) or attempt == GATE_ATTEMPTS:
                break
        runs.append(s)
        attempts.append(attempt)
        probes.append([before, after])
    return {"runs": runs, "attempts": attempts, "probes": probes}


# Fewer than the somrl side's 5: a MiniSom round takes 1.3-2 s, a somrl round 40 ms.
GATE_ATTEMPTS = 3


def minisom_online(d, steps, reps):
    import minisom
    data, w0 = load(d)
    m = meta(d)

    def round_s():
        som = minisom.MiniSom(m["rows"], m["cols"], m["dim"], sigma=m["sigma"], learning_rate=0.5, random_seed=1)
        som._weights = w0.astype(np.float64).copy()
        t = time.perf_counter()
        som.train(data, steps, random_order=False)
        return (time.perf_counter() - t) / steps

    res = gated(round_s, reps)
    print(json.dumps({"median_s": statistics.median(res["runs"]), **res}))


def somoclu_batch(d, epochs, reps):
    import somoclu
    data, w0 = load(d)
    m = meta(d)
    units = m["rows"] * m["cols"]
    runs = []
    for _ in range(reps):
        som = somoclu.Somoclu(m["cols"], m["rows"], initialcodebook=w0.reshape(units, m["dim"]).copy(), compactsupport=False)
        t = time.perf_counter()
        som.train(data, epochs=epochs, radius0=m["sigma"], radiusN=1, scale0=0.5, scaleN=0.01)
        runs.append(time.perf_counter() - t)
    out("median_s", runs)


def numpy_batch(d, epochs, reps):
    """A batch SOM in plain NumPy: BMUs by a matrix product, Voronoi sums, the neighbourhood
    applied once per epoch (the same algorithm as somrl's batch map)."""
    data, w0 = load(d)
    m = meta(d)
    units, dim = m["rows"] * m["cols"], m["dim"]
    x = data.astype(np.float32)
    xx, yy = np.meshgrid(np.arange(m["rows"]), np.arange(m["cols"]), indexing="ij")
    pos = np.stack([xx.ravel(), yy.ravel()], axis=1).astype(np.float32)
    d2 = ((pos[:, None, :] - pos[None, :, :]) ** 2).sum(-1)
    runs = []
    for _ in range(reps):
        w = w0.reshape(units, dim).astype(np.float32).copy()
        t = time.perf_counter()
        for e in range(epochs):
            sigma = m["sigma"] / (1 + e / (epochs / 2))
            g = x @ w.T
            bmu = np.argmin((w * w).sum(1)[None, :] - 2 * g, axis=1)
            counts = np.bincount(bmu, minlength=units).astype(np.float32)
            sums = np.zeros((units, dim), np.float32)
            np.add.at(sums, bmu, x)
            h = np.exp(-d2 / (2 * sigma * sigma))
            den = h @ counts
            num = h @ sums
            ok = den > 0
            w[ok] = num[ok] / den[ok, None]
        runs.append(time.perf_counter() - t)
    out("median_s", runs)


def blas_floor(d, epochs, reps):
    """The matrix product of the BMU distances alone (samples x dim by dim x units, f32: 10,000 x
    100 by 100 x 400 for the small workload), per epoch."""
    data, w0 = load(d)
    x = data.astype(np.float32)
    w = w0.reshape(-1, x.shape[1]).astype(np.float32)
    runs = []
    for _ in range(reps):
        t = time.perf_counter()
        for _ in range(epochs):
            g = x @ w.T
        runs.append(time.perf_counter() - t)
    assert g.shape == (x.shape[0], w.shape[0])
    out("median_s", runs)


def numpy_quantize(d, threads, reps):
    """The nearest unit of every sample in NumPy: argmin over units of ||w||^2 - 2 x.w, the
    product in blocks of 4,096 samples (a float32 BLAS product, threads from the environment).
    Writes the winners to DIR/winners_numpy_tTHREADS.u32."""
    data, w = load(d, "trained.f32")
    w = np.ascontiguousarray(w.reshape(-1, data.shape[1]))
    runs = []
    for _ in range(reps):
        t = time.perf_counter()
        ww = (w * w).sum(1)
        winners = np.empty(data.shape[0], np.int64)
        for i in range(0, data.shape[0], 4096):
            g = data[i:i + 4096] @ w.T
            winners[i:i + 4096] = np.argmin(ww[None, :] - 2 * g, axis=1)
        runs.append(time.perf_counter() - t)
    winners.astype("<u4").tofile(f"{d}/winners_numpy_t{threads}.u32")
    out("median_s", runs)


def faiss_quantize(d, threads, reps):
    """faiss's exact nearest-neighbour search of every sample among the units
    (`IndexFlatL2`, k = 1) with THREADS OpenMP threads; the time of `search` alone (the index
    holds a copy of the units, as a map does). Writes the winners to
    DIR/winners_faiss_tTHREADS.u32."""
    import faiss
    faiss.omp_set_num_threads(threads)
    data, w = load(d, "trained.f32")
    index = faiss.IndexFlatL2(data.shape[1])
    index.add(np.ascontiguousarray(w.reshape(-1, data.shape[1])))
    runs = []
    for _ in range(reps):
        t = time.perf_counter()
        _, winners = index.search(data, 1)
        runs.append(time.perf_counter() - t)
    winners[:, 0].astype("<u4").tofile(f"{d}/winners_faiss_t{threads}.u32")
    out("median_s", runs)


def exact_order(x, a, b):
    """-1, 0 or 1 as the squared distance of x to a is below, equal to or above that to b, in
    exact arithmetic (every f32 is an integer multiple of 2^-149; scaled by 2^149 in float64,
    which is exact, they are integers, and Python's integers do not round)."""
    da = np.square(x.astype(np.float64) - a).sum()
    db = np.square(x.astype(np.float64) - b).sum()
    # The float64 sums err by at most dim * 2^-53 relatively (the differences of f32 values are
    # exact in float64 unless their exponents are far apart, which rounds them as little).
    if abs(da - db) > 1e-12 * max(da, db):
        return -1 if da < db else 1
    s = 2.0 ** 149
    xi, ai, bi = ([int(v) for v in (u.astype(np.float64) * s)] for u in (x, a, b))
    ea = sum((p - q) ** 2 for p, q in zip(xi, ai))
    eb = sum((p - q) ** 2 for p, q in zip(xi, bi))
    return (ea > eb) - (ea < eb)


def check_winners(d, *_):
    """Compares the winners the sides wrote to DIR/winners_*.u32 with faiss's (one thread):
    where two disagree, the exact distances tell a tie from a mistake. Prints JSON."""
    import glob
    import os
    data, w = load(d, "trained.f32")
    w = w.reshape(-1, data.shape[1])
    ref_path = f"{d}/winners_faiss_t1.u32"
    ref = np.fromfile(ref_path, dtype="<u4")
    report = {"samples": int(data.shape[0]), "reference": os.path.basename(ref_path), "sides": {}}
    for path in sorted(glob.glob(f"{d}/winners_*.u32")):
        if path == ref_path:
            continue
        other = np.fromfile(path, dtype="<u4")
        diff = np.nonzero(other != ref)[0]
        counts = {"disagree": int(diff.size), "ties": 0, "side_farther": 0, "faiss_farther": 0, "first": []}
        for i in diff:
            order = exact_order(data[i], w[other[i]], w[ref[i]])
            key = "ties" if order == 0 else ("side_farther" if order > 0 else "faiss_farther")
            counts[key] += 1
            if len(counts["first"]) < 20:
                # sample, the side's unit, faiss's unit, which is nearer in exact arithmetic
                counts["first"].append([int(i), int(other[i]), int(ref[i]), key])
        report["sides"][os.path.basename(path)[len("winners_"):-len(".u32")]] = counts
    one, two = (np.fromfile(f"{d}/winners_somrl_t{t}.u32", dtype="<u4") for t in (1, 2))
    report["somrl_threads_agree"] = bool(np.array_equal(one, two))
    print(json.dumps(report))


def gym_qlearn(_d, updates, reps):
    """Q-learning with a NumPy Q-table on a Gymnasium environment: the 10 x 10 gridworld of the
    comparison, uniformly random exploration, alpha 0.1, gamma 0.99."""
    import gymnasium as gym
    from gymnasium import spaces

    class Grid(gym.Env):
        def __init__(self):
            self.observation_space = spaces.Discrete(100)
            self.action_space = spaces.Discrete(4)
            self.pos = 0

        def reset(self, seed=None, options=None):
            super().reset(seed=seed)
            self.pos = 0
            return 0, {}

        def step(self, a):
            x, y = self.pos % 10, self.pos // 10
            if a == 0:
                y = max(y - 1, 0)
            elif a == 1:
                x = min(x + 1, 9)
            elif a == 2:
                y = min(y + 1, 9)
            else:
                x = max(x - 1, 0)
            self.pos = y * 10 + x
            done = self.pos == 99
            return self.pos, (0.0 if done else -1.0), done, False, {}

    # Through gym.make, as users do: with Gymnasium's standard wrappers (order enforcing, the
    # passive environment checker, a time limit) around the environment.
    gym.register(id="SomrlGrid-v0", entry_point=Grid, max_episode_steps=1000)
    runs = []
    for _ in range(reps):
        env = gym.make("SomrlGrid-v0")
        q = np.zeros((100, 4))
        rng = np.random.default_rng(1)
        s, _ = env.reset(seed=1)
        t = time.perf_counter()
        for _ in range(updates):
            a = int(rng.integers(4))
            s2, r, term, trunc, _ = env.step(a)
            target = r if term else r + 0.99 * q[s2].max()
            q[s, a] += 0.1 * (target - q[s, a])
            s = env.reset()[0] if (term or trunc) else s2
        runs.append(updates / (time.perf_counter() - t))
    out("per_s", runs)


if __name__ == "__main__":
    name, d = sys.argv[1], sys.argv[2]
    args = [int(a) for a in sys.argv[3:]]
    {
        "minisom-online": minisom_online,
        "somoclu-batch": somoclu_batch,
        "numpy-batch": numpy_batch,
        "blas-floor": blas_floor,
        "numpy-quantize": numpy_quantize,
        "faiss-quantize": faiss_quantize,
        "check-winners": check_winners,
        "gym-qlearn": gym_qlearn,
    }[name](d, *args)
