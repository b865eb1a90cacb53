#!/usr/bin/env python3
"""Gymnasium rows of `make bench` (docs/performance.md), in one run:

  single   one It2Nav-v0 through gymnasium.make (its default wrappers:
           the order enforcer and the passive checker), steps per second
           of a fixed action pattern (straight on, a left turn every third
           step), resetting at each episode's end;
  batched  It2NavVectorEnv, 256 environments stepped in C over 2 threads
           (one Python call per step of all), steps per second.

    bench_gym.py --json FILE [--reps R]

Needs build/venv's python with gymnasium and it2lab (make gym)."""
import argparse
import json
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import gymnasium  # noqa: E402
import it2lab.gym  # noqa: E402,F401
from it2lab.study.stats import quantiles  # noqa: E402

SINGLE_STEPS, BATCH_ENVS, BATCH_STEPS = 20000, 256, 400


def single():
    env = gymnasium.make("It2Nav-v0")
    env.reset(seed=1)
    t0 = time.perf_counter()
    for k in range(SINGLE_STEPS):
        _, _, term, trunc, _ = env.step(1 if k % 3 == 0 else 2)
        if term or trunc:
            env.reset()
    dt = time.perf_counter() - t0
    env.close()
    return SINGLE_STEPS / dt


def batched():
    vec = it2lab.gym.It2NavVectorEnv(num_envs=BATCH_ENVS, threads=2)
    vec.reset(seed=1)
    actions = np.full(BATCH_ENVS, 2, dtype=np.int32)
    actions[::3] = 1
    t0 = time.perf_counter()
    for _ in range(BATCH_STEPS):
        vec.step(actions)
    dt = time.perf_counter() - t0
    vec.close()
    return BATCH_ENVS * BATCH_STEPS / dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--json", required=True)
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    rows = []
    for name, fn, extra in (("single", single, {"steps": SINGLE_STEPS}),
                            ("batched", batched, {"envs": BATCH_ENVS, "threads": 2})):
        row = {"section": "gym", "name": name, "n": 0, "unit": "per_s", **extra}
        row.update(quantiles([fn() for _ in range(a.reps)]))
        rows.append(row)
    print("Gymnasium steps/s (median [min, max] of %d reps):" % a.reps)
    for r in rows:
        print("  %-10s %9.0f [%9.0f, %9.0f]" % (r["name"], r["median"], r["min"], r["max"]))
    with open(a.json, "w") as f:
        json.dump({"reps": a.reps, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
