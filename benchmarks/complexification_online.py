"""Complexification on-line (Algorithm 1): learning after the switch vs from scratch.

Trains 3v2 `cmac` keepers for `--source-hours`, then for `--hours` more compares, per seed:
the cmac keepers continuing, fresh `cmac2d` keepers, and `cmac2d` keepers complexified from
each keeper's own cmac. Prints the mean hold time of each block of the learning curve.
Run from the repository root: `.venv/bin/python benchmarks/complexification_online.py`.
"""
from __future__ import annotations

import argparse
import copy
import time

import numpy as np

from keepaway_sim import TaskConfig
from keeper_agents.representations import make_representation
from keeper_agents.trainer import TrainConfig, train
from transfer_tools.methods.complexification import complexify


def blocks(hours: np.ndarray, holds: np.ndarray, total: float, n: int) -> list[float]:
    edges = np.linspace(0, total, n + 1)
    return [float(holds[(hours > a) & (hours <= b)].mean()) for a, b in zip(edges, edges[1:])]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--source-hours", type=float, default=10.0)
    ap.add_argument("--hours", type=float, default=5.0)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--blocks", type=int, default=5)
    ap.add_argument("--target-params", default="{}", help="cmac2d params as JSON")
    args = ap.parse_args(argv)
    import json
    tparams = json.loads(args.target_params)
    task = TaskConfig()
    print(f"# complexification on-line, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; "
          f"source cmac {args.source_hours} h, then {args.hours} h in blocks of "
          f"{args.hours / args.blocks:.2f} h (mean hold s per block)")
    for seed in range(args.seeds):
        src = train(TrainConfig(representation="cmac", hours=args.source_hours, seed=seed))
        print(f"seed {seed}: source last-200 hold {src.hold_time_s[-200:].mean():.2f} s")
        runs = {
            "cmac continues": [copy.deepcopy(r) for r in src.representations],
            "cmac2d fresh": [make_representation("cmac2d", task, tparams, 10 * seed + k)
                             for k in range(3)],
            "cmac2d complexified": [complexify(copy.deepcopy(r), make_representation(
                "cmac2d", task, tparams, 10 * seed + k)) for k, r in
                enumerate(src.representations)],
        }
        for label, reps in runs.items():
            name = reps[0].name
            t0 = time.perf_counter()
            res = train(TrainConfig(representation=name, hours=args.hours, seed=100 + seed,
                                    params=tparams if name == "cmac2d" else {}),
                        representations=reps)
            curve = blocks(res.sim_hours, res.hold_time_s, args.hours, args.blocks)
            print(f"| {seed} | {label} | " + " | ".join(f"{v:.2f}" for v in curve)
                  + f" | {time.perf_counter() - t0:.0f} s wall |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
