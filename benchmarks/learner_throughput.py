"""Learning throughput per representation on 3v2 (sim hours per wall minute, cycles/s).

All conditions run in this one process, interleaved over repeats (the machine is shared):
the simulator's own benchmark-policy throughput (in-kernel hand-coded policy, run_episodes),
the hand-coded policy through the per-cycle KeepawayGame API the trainer uses, every
representation learning from scratch, and cmac learning on from trained checkpoints (long
holds: a decision almost every cycle).
    python benchmarks/learner_throughput.py --hours 1 --repeats 3 \\
        --cmac-checkpoints runs/learning_curves/cmac/seed_0/checkpoints
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from keeper_agents.trainer import TrainConfig, evaluate_policy, make_task, train  # noqa: E402
from keepaway_sim.clock import CYCLES_PER_HOUR  # noqa: E402


def kernel_policy(hours: float, seed: int) -> tuple[float, float]:
    """cycles/s and mean hold of the simulator's batched in-kernel hand-coded policy."""
    from keepaway_sim.batched import run_episodes
    task = make_task(TrainConfig())
    n = max(int(hours * CYCLES_PER_HOUR / 100), 1)
    t0 = time.perf_counter()
    rec = run_episodes(task, "hand_coded", n, seed=seed, n_games=1, parallel=False)
    wall = time.perf_counter() - t0
    return float(rec.cycles.sum()) / wall, float(rec.cycles.mean()) / 10


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--hours", type=float, default=1.0, help="sim hours per measurement")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--reps", default="cmac,rbf,nn,neat,cmac2d")
    p.add_argument("--cmac-checkpoints", help="trained cmac keepers (learned regime)")
    args = p.parse_args(argv)
    task = make_task(TrainConfig())
    train(TrainConfig(hours=0.02))  # warm up the kernels (numba cache)
    kernel_policy(0.02, 0)
    rows: dict[str, list[tuple[float, float]]] = {}
    for r in range(args.repeats):
        c, hold = kernel_policy(args.hours, r)
        rows.setdefault("simulator kernel, hand-coded policy (run_episodes)", []).append((c, hold))
        ends, holds, cycles, wall = evaluate_policy("hand_coded", task, args.hours, r)
        rows.setdefault("per-cycle API, hand-coded policy", []).append(
            (cycles / wall, holds.mean()))
        for rep in args.reps.split(","):
            res = train(TrainConfig(representation=rep, hours=args.hours, seed=r))
            rows.setdefault(f"{rep} learning (from scratch)", []).append(
                (res.total_cycles / res.wall_s, res.hold_time_s.mean()))
        if args.cmac_checkpoints:
            res = train(TrainConfig(hours=args.hours, seed=100 + r,
                                    init_from=args.cmac_checkpoints))
            rows.setdefault("cmac learning (from trained checkpoints)", []).append(
                (res.total_cycles / res.wall_s, res.hold_time_s.mean()))
        print(f"repeat {r + 1}/{args.repeats} done", file=sys.stderr, flush=True)
    api = np.median([c for c, _ in rows["per-cycle API, hand-coded policy"]])
    kern = np.median([c for c, _ in rows["simulator kernel, hand-coded policy (run_episodes)"]])
    print(f"\n{args.hours:g} sim h per measurement, median of {args.repeats} interleaved "
          "repeats\n")
    print("| condition | mean hold (s) | cycles/s | sim h / wall min | vs per-cycle API "
          "hand-coded | vs kernel hand-coded |")
    print("|---|---|---|---|---|---|")
    for name, vals in rows.items():
        c = float(np.median([v[0] for v in vals]))
        h = float(np.mean([v[1] for v in vals]))
        print(f"| {name} | {h:.1f} | {c:,.0f} | {c / CYCLES_PER_HOUR * 60:.1f} | "
              f"{c / api:.2f} | {c / kern:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
