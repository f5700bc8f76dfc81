#!/usr/bin/env python3
"""Reference data for qlearn's FrozenLake and Taxi (crates/qlearn/tests/gymnasium_worlds.rs).

Writes Gymnasium's transition tables `env.unwrapped.P` (for each state and action the list of
(probability, next state, reward, terminated), in Gymnasium's order) and start distributions
`env.unwrapped.initial_state_distrib` for FrozenLake 4x4 and 8x8, slippery and not, and Taxi, dry and rainy,
as JSON. Python's floats are written in their shortest round-trip form, so the test compares
them bit for bit.

    python3 -m venv .venv && .venv/bin/pip install gymnasium==1.4.0
    .venv/bin/python benches/compare/gymnasium_reference.py > crates/qlearn/tests/data/gymnasium_worlds.json
"""
import json
import sys

import gymnasium as gym
import numpy as np

WORLDS = [
    # name, environment id, keyword arguments
    ("frozen_lake_4x4_slippery", "FrozenLake-v1", {"map_name": "4x4", "is_slippery": True}),
    ("frozen_lake_4x4", "FrozenLake-v1", {"map_name": "4x4", "is_slippery": False}),
    ("frozen_lake_8x8_slippery", "FrozenLake8x8-v1", {"is_slippery": True}),
    ("frozen_lake_8x8", "FrozenLake8x8-v1", {"is_slippery": False}),
    ("taxi", "Taxi-v4", {}),
    ("taxi_rainy", "Taxi-v4", {"is_rainy": True, "rainy_probability": 0.8}),
]

out = {"gymnasium": gym.__version__, "numpy": np.__version__, "worlds": []}
for name, env_id, kwargs in WORLDS:
    env = gym.make(env_id, **kwargs)
    u = env.unwrapped
    n_states, n_actions = int(env.observation_space.n), int(env.action_space.n)
    p = [
        [
            [[float(prob), int(nxt), float(rew), bool(term)] for prob, nxt, rew, term in u.P[s][a]]
            for a in range(n_actions)
        ]
        for s in range(n_states)
    ]
    out["worlds"].append({
        "name": name,
        "id": env_id,
        "kwargs": kwargs,
        "max_episode_steps": env.spec.max_episode_steps,
        "n_states": n_states,
        "n_actions": n_actions,
        "P": p,
        "initial_state_distrib": [float(x) for x in u.initial_state_distrib],
    })
json.dump(out, sys.stdout, separators=(",", ":"))
sys.stdout.write("\n")
