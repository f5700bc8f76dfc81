#!/usr/bin/env python3
"""The other libraries' side of the comparison (benches/compare/run).

Each workload reads the data and initial weights that `compare_somrl write-data` wrote, runs
once or a few times, and prints its timing as JSON: {"median_s": ..., "runs": [...]} or
{"per_s": ..., "runs": [...]}.

    python anchors.py WORKLOAD DIR ARGS...
"""
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np


def load(d):
    data = np.fromfile(f"{d}/data.f32", dtype="<f4").reshape(10000, 100)
    weights = np.fromfile(f"{d}/weights.f32", dtype="<f4").reshape(20, 20, 100)
    return data, weights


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

    def round_s():
        som = minisom.MiniSom(20, 20, 100, sigma=3.0, learning_rate=0.5, random_seed=1)
        som._weights = w0.astype(np.float64).copy()
        t = time.perf_counter()
        som.train(data, steps, random_order=False)
        return (time.perf_counter() - t) / steps

    res = gated(round_s, reps)
    print(json.dumps({"median_s": statistics.median(res["runs"]), **res}))


def somoclu_batch(d, epochs, reps):
    import somoclu
    data, w0 = load(d)
    runs = []
    for _ in range(reps):
        som = somoclu.Somoclu(20, 20, initialcodebook=w0.reshape(400, 100).copy(), compactsupport=False)
        t = time.perf_counter()
        som.train(data, epochs=epochs, radius0=3, radiusN=1, scale0=0.5, scaleN=0.01)
        runs.append(time.perf_counter() - t)
    out("median_s", runs)


def numpy_batch(d, epochs, reps):
    """A batch SOM in plain NumPy: BMUs by a matrix product, Voronoi sums, the neighbourhood
    applied once per epoch (the same algorithm as somrl's batch map)."""
    data, w0 = load(d)
    x = data.astype(np.float32)
    xx, yy = np.meshgrid(np.arange(20), np.arange(20), indexing="ij")
    pos = np.stack([xx.ravel(), yy.ravel()], axis=1).astype(np.float32)
    d2 = ((pos[:, None, :] - pos[None, :, :]) ** 2).sum(-1)
    runs = []
    for _ in range(reps):
        w = w0.reshape(400, 100).astype(np.float32).copy()
        t = time.perf_counter()
        for e in range(epochs):
            sigma = 3.0 / (1 + e / (epochs / 2))
            g = x @ w.T
            bmu = np.argmin((w * w).sum(1)[None, :] - 2 * g, axis=1)
            counts = np.bincount(bmu, minlength=400).astype(np.float32)
            sums = np.zeros((400, 100), np.float32)
            np.add.at(sums, bmu, x)
            h = np.exp(-d2 / (2 * sigma * sigma))
            den = h @ counts
            num = h @ sums
            ok = den > 0
            w[ok] = num[ok] / den[ok, None]
        runs.append(time.perf_counter() - t)
    out("median_s", runs)


def blas_floor(d, epochs, reps):
    """The matrix product of the BMU distances alone (10,000 x 100 by 100 x 400, f32), per epoch."""
    data, w0 = load(d)
    x = data.astype(np.float32)
    w = w0.reshape(400, 100).astype(np.float32)
    runs = []
    for _ in range(reps):
        t = time.perf_counter()
        for _ in range(epochs):
            g = x @ w.T
        runs.append(time.perf_counter() - t)
    assert g.shape == (10000, 400)
    out("median_s", runs)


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
        "gym-qlearn": gym_qlearn,
    }[name](d, *args)
