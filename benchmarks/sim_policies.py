"""Benchmark keeper policies in the simulator: hold time (95% CI) and how episodes end.

Usage: python benchmarks/sim_policies.py [--episodes 1000] [--seed 0] [--physics v9|server19]
Prints one markdown table row per (task, region, policy).
"""

from __future__ import annotations

import argparse
import sys
import time

from keepaway_sim import TaskConfig
from keepaway_sim.evaluation import evaluate

TASKS = [(3, 2, 20.0), (4, 3, 20.0), (5, 4, 20.0), (4, 3, 25.0), (4, 3, 30.0)]
POLICIES = ["random", "always_hold", "hand_coded"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=1000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-noise", action="store_true")
    p.add_argument("--physics", default="v9", help="physics preset (default %(default)s)")
    args = p.parse_args(argv)
    print(f"episodes per row {args.episodes}, seed {args.seed}, noise {not args.no_noise}, "
          f"physics {args.physics}")
    print("| task | region | policy | episodes | hold time (s), mean +- 95% CI | ball out "
          "| taken |")
    print("|---|---|---|---|---|---|---|")
    t0 = time.perf_counter()
    for n, m, size in TASKS:
        task = TaskConfig(n, m, size, args.physics)
        for name in POLICIES:
            s = evaluate(task, name, args.episodes, args.seed, noise=not args.no_noise)
            print(f"| {task.name} | {size:g} m | {name} | {s.episodes} | {s.mean_s:.2f} +- "
                  f"{s.ci95_s:.2f} | {100 * s.share_ball_out:.1f}% | "
                  f"{100 * s.share_taken:.1f}% |", flush=True)
    print(f"wall time {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
