"""Benchmark keeper policies and simulator speed: ``python -m keepaway_sim.cli.benchmark``.

Prints mean hold time (95% CI) and end shares per policy, and simulated cycles per second.
"""

from __future__ import annotations

import sys
import time

from keepaway_sim.batched import BatchedGames
from keepaway_sim.cli.args import SEED, Parser, task_name, fail, number
from keepaway_sim.evaluation import evaluate
from keepaway_sim.policies import POLICIES
from keepaway_sim.task import TaskConfig


def build_parser() -> Parser:
    p = Parser(prog="sim_benchmark", description=__doc__.splitlines()[0])
    p.add_argument("--task", type=task_name, default="3v2", help="e.g. 3v2, 4v3, 5v4")
    p.add_argument("--region", type=number("[8, 68]"), default=20.0,
                   help="region side in metres")
    p.add_argument("--physics", default="v9",
                   help="physics preset: v9 or server19 (default %(default)s)")
    p.add_argument("--policy", action="append", choices=sorted(POLICIES),
                   help="policy to evaluate (repeatable; default all)")
    p.add_argument("--episodes", type=number("[2, 1e8]", integer=True), default=1000,
                   help="episodes per policy")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--no-noise", action="store_true")
    p.add_argument("--throughput-cycles", type=number("[0, 1e9]", integer=True), default=0,
                   help="also time this many batched cycles per game (64 games)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Print the policy table (and optionally the batched throughput)."""
    args = build_parser().parse_args(argv)
    try:
        task = TaskConfig.from_name(args.task, args.region, args.physics)
    except ValueError as exc:
        return fail("sim_benchmark", exc)
    for name in args.policy or sorted(POLICIES):
        s = evaluate(task, name, args.episodes, args.seed, noise=not args.no_noise)
        print(f"{task.name} {task.region_size_m:g}m {task.physics} {name:12s} {s.line()}")
    if args.throughput_cycles > 0:
        games = BatchedGames(task, 64, seed=args.seed, noise=not args.no_noise)
        games.run("hand_coded", 10)
        before = games.total_cycles
        t0 = time.perf_counter()
        games.run("hand_coded", args.throughput_cycles)
        rate = (games.total_cycles - before) / (time.perf_counter() - t0)
        print(f"{task.name} batched 64 games hand_coded: {rate:,.0f} cycles/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
