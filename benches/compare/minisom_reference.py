#!/usr/bin/env python3
"""Reference data for som-core's MiniSom equivalence test (crates/som-core/tests/minisom.rs).

Trains MiniSom 2.3.6 with `train(data, T, random_order=False)` from given initial weights and
writes the data, the initial weights and the final weights of each case as JSON.

    python3 -m venv .venv && .venv/bin/pip install numpy minisom==2.3.6
    .venv/bin/python benches/compare/minisom_reference.py > crates/som-core/tests/data/minisom_reference.json
"""
import json
import sys

import minisom
import numpy as np


CASES = [
    # name, rows (x), cols (y), dim, samples, steps, sigma, learning rate, seed
    ("rect_5x6_d4", 5, 6, 4, 60, 500, 1.5, 0.5, 1),
    ("rect_3x7_d3_odd_steps", 3, 7, 3, 41, 137, 2.0, 0.3, 2),
    ("rect_8x8_d10", 8, 8, 10, 200, 1000, 3.0, 0.8, 3),
]

out = {"minisom": "2.3.6", "numpy": np.__version__, "cases": []}
for name, x, y, dim, n, steps, sigma, lr, seed in CASES:
    rng = np.random.RandomState(seed)
    data = rng.normal(size=(n, dim)) * rng.uniform(0.5, 3.0, size=dim)
    som = minisom.MiniSom(x, y, dim, sigma=sigma, learning_rate=lr, random_seed=seed)
    init = som.get_weights().copy()
    som.train(data, steps, random_order=False)
    out["cases"].append({
        "name": name,
        "rows": x,
        "cols": y,
        "dim": dim,
        "steps": steps,
        "sigma": sigma,
        "learning_rate": lr,
        "data": data.reshape(-1).tolist(),
        "initial_weights": init.reshape(-1).tolist(),
        "final_weights": som.get_weights().reshape(-1).tolist(),
        "quantization_error": float(som.quantization_error(data)),
    })
json.dump(out, sys.stdout, separators=(",", ":"))
sys.stdout.write("\n")
