#!/usr/bin/env python3
"""Reference data for som-core's MiniSom query test (crates/som-core/tests/minisom_labels.rs):
`activate`, `activation_response`, `labels_map`, `distance_map` (scaling 'sum' and 'mean') and
the majority vote of MiniSom's classification example, on rectangular and hexagonal maps.

Each case trains MiniSom 2.3.6 briefly (so the map is ordered) and writes its final weights,
the data, the labels and every query's answer as JSON. The Rust test builds a som-core map
from the same weights. MiniSom indexes units [x, y]; a rectangular som-core map of rows = x,
cols = y takes the weights in row-major order; a hexagonal one takes rows = y, cols = x (its
odd rows are shifted, as MiniSom's odd y lines are), unit = y * x_size + x.

    python3 -m venv .venv && .venv/bin/pip install numpy minisom==2.3.6
    .venv/bin/python benches/compare/minisom_labels_reference.py > crates/som-core/tests/data/minisom_labels_reference.json
"""
import json
import sys
from collections import Counter

import minisom
import numpy as np


CASES = [
    # name, x size, y size, topology, dim, samples, classes, steps, seed
    ("rect_6x5_d3", 6, 5, "rectangular", 3, 50, 3, 400, 11),
    ("hex_4x6_d3", 4, 6, "hexagonal", 3, 90, 4, 400, 12),
]


def classify(som, winmap, data):
    """MiniSom's classification example (examples/Classification.ipynb): the most common label
    of the winner's, or the most common label overall for a winner no label hit."""
    default = sum(winmap.values(), Counter()).most_common()[0][0]
    return [winmap[som.winner(x)].most_common()[0][0] if som.winner(x) in winmap else default
            for x in data]


out = {"minisom": minisom.__version__ if hasattr(minisom, "__version__") else "2.3.6",
       "numpy": np.__version__, "cases": []}
for name, xs, ys, topology, dim, n, classes, steps, seed in CASES:
    rng = np.random.RandomState(seed)
    centres = rng.uniform(-3.0, 3.0, size=(classes, dim))
    labels = rng.randint(classes, size=n)
    data = centres[labels] + rng.normal(scale=0.8, size=(n, dim))
    som = minisom.MiniSom(xs, ys, dim, sigma=1.5, learning_rate=0.5, topology=topology,
                          random_seed=seed)
    som.random_weights_init(data)
    som.train(data, steps, random_order=False)
    w = som.get_weights()
    probes = rng.normal(scale=2.0, size=(5, dim))
    winmap = som.labels_map(data, labels.tolist())
    out["cases"].append({
        "name": name,
        "x": xs,
        "y": ys,
        "topology": topology,
        "dim": dim,
        "weights_xy": w.reshape(-1).tolist(),
        "data": data.reshape(-1).tolist(),
        "labels": labels.tolist(),
        "probes": probes.reshape(-1).tolist(),
        "activate_xy": [som.activate(p).reshape(-1).tolist() for p in probes],
        "winners_xy": [list(map(int, som.winner(x))) for x in data],
        "activation_response_xy": som.activation_response(data).reshape(-1).tolist(),
        "labels_map": [[int(i), int(j), {str(k): int(v) for k, v in c.items()}]
                       for (i, j), c in sorted(winmap.items())],
        "distance_map_sum_xy": som.distance_map(scaling="sum").reshape(-1).tolist(),
        "distance_map_mean_xy": som.distance_map(scaling="mean").reshape(-1).tolist(),
        "classify_data": [int(c) for c in classify(som, winmap, data)],
    })
json.dump(out, sys.stdout, separators=(",", ":"))
sys.stdout.write("\n")
