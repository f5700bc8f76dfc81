#!/usr/bin/env python3
"""Reference data for som-plot's U-matrix test against MiniSom (crates/som-plot/tests/minisom.rs).

For hexagonal maps of given weights, MiniSom 2.3.6's `distance_map(scaling="mean")` (the mean
distance to the 6 neighbours, divided by its maximum). MiniSom's unit weights[x, y] is som-core's
unit (row y, column x) on a hexagonal lattice (MiniSom shifts its hexagonal rows along x).

    python3 -m venv .venv && .venv/bin/pip install numpy minisom==2.3.6
    .venv/bin/python benches/compare/minisom_distance_map.py > crates/som-plot/tests/data/minisom_distance_map.json
"""
import json
import sys

import minisom
import numpy as np

CASES = [
    # name, x, y, dim, seed
    ("hex_x5_y6_d3", 5, 6, 3, 1),
    ("hex_x6_y4_d2", 6, 4, 2, 2),
]

out = {"minisom": "2.3.6", "numpy": np.__version__, "cases": []}
for name, x, y, dim, seed in CASES:
    som = minisom.MiniSom(x, y, dim, topology="hexagonal", random_seed=seed)
    weights = np.random.RandomState(seed).normal(size=(x, y, dim))
    som._weights = weights.copy()
    out["cases"].append({
        "name": name,
        "x": x,
        "y": y,
        "dim": dim,
        "weights": weights.reshape(-1).tolist(),
        "distance_map": som.distance_map(scaling="mean").reshape(-1).tolist(),
    })
json.dump(out, sys.stdout, separators=(",", ":"))
sys.stdout.write("\n")
