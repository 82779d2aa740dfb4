"""Population-parallel NEAT throughput: simulated hours of 3v2 NEAT training per wall minute.

    .venv/bin/python benchmarks/neat_population.py --generations 3 --pop 100

Evolves a fresh population for a few generations with every genome of a generation played at
once in the batched kernel (keeper_agents.neat_generations), and, unless --no-reference, the same
generations with today's on-line turn-taking trainer (one KeepawayGame, genomes in turn).
Prints training hours (the genomes' episodes; idle kernel games excluded) per wall minute and
the wall time that rate implies for the issue's target, 700 simulated hours.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from keeper_agents.neat_generations import (assign_and_advance, play_generation,  # noqa: E402
                                            train_generations)
from keeper_agents.representations import make_representation  # noqa: E402
from keeper_agents.trainer import TrainConfig, keeper_seeds, train  # noqa: E402
from keepaway_sim import TaskConfig  # noqa: E402

TARGET_HOURS = 700.0


def _warm(_: int) -> None:
    task = TaskConfig()
    reps = [make_representation("neat", task, {"pop_size": 4, "episodes_per_genome": 1}, seed=1)]
    train_generations(task, reps, hours=0.01, seed=1)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--generations", type=int, default=3)
    p.add_argument("--pop", type=int, default=100, help="population size (paper: 100)")
    p.add_argument("--episodes", type=int, default=5, help="episodes per genome")
    p.add_argument("--independent", action="store_true",
                   help="one population per keeper (default: one shared population)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=1, help="processes playing the chunks")
    p.add_argument("--no-reference", action="store_true", help="skip the turn-taking trainer")
    args = p.parse_args(argv)
    task = TaskConfig()
    params = {"pop_size": args.pop, "episodes_per_genome": args.episodes}
    n = 1 if not args.independent else task.n_keepers
    mode = "independent" if args.independent else "shared"
    print(f"# 3v2 NEAT, population {args.pop}, {args.episodes} episodes per genome, {mode}; "
          f"{platform.node()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    _warm(0)  # kernel compile/load outside the timing
    reps = [make_representation("neat", task, params, seed=s)
            for s in keeper_seeds(args.seed, n)]
    pool = ProcessPoolExecutor(args.workers) if args.workers > 1 else None
    if pool is not None:  # start the workers (and load the kernels there) outside the timing
        list(pool.map(_warm, range(args.workers)))
    t0 = time.perf_counter()
    hours_used, stepped, gens = 0.0, 0, 0
    while gens < args.generations:  # whole generations (train_generations' loop, no budget)
        play = play_generation(task, reps, args.seed, pool=pool)
        assign_and_advance(reps, play)
        hours_used += sum(c for eps in play.cycles for c in eps) / 36_000
        stepped += play.simulated_cycles
        gens += 1
    wall = time.perf_counter() - t0
    if pool is not None:
        pool.shutdown()
    rate = hours_used / (wall / 60.0)
    print(f"population-parallel (batched kernel, {args.workers} worker(s)): {gens} generations, {hours_used:.2f} sim h "
          f"of training ({stepped / 36_000:.2f} h stepped, idle games included) in {wall:.1f} s "
          f"= {rate:.1f} sim h / wall min; 700 h would take {TARGET_HOURS / rate:.1f} min")
    if not args.no_reference:
        cfg = TrainConfig(representation="neat", hours=hours_used, seed=args.seed,
                          params=params, shared=not args.independent)
        res = train(cfg)
        ref = res.total_cycles / 36_000 / (res.wall_s / 60.0)
        print(f"turn-taking on-line trainer (KeepawayGame): {res.total_cycles / 36_000:.2f} sim h "
              f"in {res.wall_s:.1f} s = {ref:.1f} sim h / wall min; ratio {rate / ref:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
