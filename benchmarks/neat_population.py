"""Population-parallel NEAT throughput: simulated hours of 3v2 NEAT training per wall minute.

    .venv/bin/python benchmarks/neat_population.py --generations 3 --pop 100

Evolves a fresh population for a few generations with every genome of a generation played at
once (keeper_agents.neat_generations): by each --paths entry, from the same seed (so the same
generations, bit for bit): `kernel` (the networks inside the kernel on numba's threads),
`kernel-1` (the same on one thread), `per-cycle` (the Python loop over BatchedGames.step, chunk by chunk: the path before the
kernel), and, unless --no-reference, the same hours with today's on-line turn-taking trainer
(one KeepawayGame, genomes in turn). Prints training hours (the genomes' episodes) and stepped
hours (idle games included) per wall minute, the process's CPU seconds (all threads), and the
wall time that rate implies for the issue's target, 700 simulated hours.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numba

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from keeper_agents.neat_generations import (assign_and_advance, play_generation,  # noqa: E402
                                            train_generations, worker_pool)
from keeper_agents.representations import make_representation  # noqa: E402
from keeper_agents.trainer import TrainConfig, keeper_seeds, train  # noqa: E402
from keepaway_sim import TaskConfig  # noqa: E402
from keepaway_sim.clock import CYCLES_PER_HOUR  # noqa: E402

TARGET_HOURS = 700.0


def _warm(_: int) -> None:
    task = TaskConfig()
    reps = [make_representation("neat", task, {"pop_size": 4, "episodes_per_genome": 1}, seed=1)]
    train_generations(task, reps, hours=0.01, seed=1)
    play_generation(task, reps, 1, kernel=False)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--generations", type=int, default=3)
    p.add_argument("--hours", type=float, default=0.0,
                   help="play whole generations until this many training hours instead")
    p.add_argument("--pop", type=int, default=100, help="population size (paper: 100)")
    p.add_argument("--episodes", type=int, default=5, help="episodes per genome")
    p.add_argument("--independent", action="store_true",
                   help="one population per keeper (default: one shared population)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=1, help="processes playing the chunks")
    p.add_argument("--no-reference", action="store_true", help="skip the turn-taking trainer")
    p.add_argument("--paths", default="kernel,per-cycle",
                   help="comma-separated batched paths to time: kernel, kernel-1, per-cycle")
    p.add_argument("--threads", type=int, default=0, help="numba threads (0: numba's default)")
    args = p.parse_args(argv)
    paths = [x for x in args.paths.split(",") if x]
    if not paths or any(x not in ("kernel", "kernel-1", "per-cycle") for x in paths):
        p.error(f"--paths takes kernel, kernel-1 and/or per-cycle, got {args.paths!r}")
    if args.threads:
        numba.set_num_threads(args.threads)
    task = TaskConfig()
    params = {"pop_size": args.pop, "episodes_per_genome": args.episodes}
    n = 1 if not args.independent else task.n_keepers
    mode = "independent" if args.independent else "shared"
    print(f"# 3v2 NEAT, population {args.pop}, {args.episodes} episodes per genome, {mode}; "
          f"{platform.node()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    _warm(0)  # kernel compile/load outside the timing
    pool = worker_pool(args.workers) if args.workers > 1 else None
    if pool is not None:  # start the workers (and load the kernels there) outside the timing
        list(pool.map(_warm, range(args.workers)))
    rates = {}
    threads = numba.get_num_threads()
    for path in paths:
        numba.set_num_threads(1 if path == "kernel-1" else threads)
        reps = [make_representation("neat", task, params, seed=s)
                for s in keeper_seeds(args.seed, n)]
        t0, c0 = time.perf_counter(), time.process_time()
        hours_used, stepped, gens, t_play, t_neat = 0.0, 0, 0, 0.0, 0.0
        while (hours_used < args.hours if args.hours > 0 else gens < args.generations):
            # whole generations (train_generations' loop, no budget)
            t1 = time.perf_counter()
            play = play_generation(task, reps, args.seed, pool=pool, kernel=path != "per-cycle")
            t2 = time.perf_counter()
            assign_and_advance(reps, play)
            t_play, t_neat = t_play + t2 - t1, t_neat + time.perf_counter() - t2
            hours_used += sum(c for eps in play.cycles for c in eps) / CYCLES_PER_HOUR
            stepped += play.simulated_cycles
            gens += 1
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        rate = rates[path] = hours_used / (wall / 60.0)
        how = (f"{args.workers} worker processes" if pool is not None else
               f"{numba.get_num_threads()} numba thread(s)" if path != "per-cycle" else "1 process")
        print(f"population-parallel, {path} ({how}): {gens} generations, {hours_used:.2f} sim h "
              f"of training, {stepped / CYCLES_PER_HOUR:.2f} h stepped, in {wall:.1f} s "
              f"(cpu {cpu:.1f} s) "
              f"= {rate:.1f} sim h / wall min; 700 h would take {TARGET_HOURS / rate:.1f} min "
              f"(playing {t_play:.1f} s, NEAT reproduction {t_neat:.1f} s)", flush=True)
    if pool is not None:
        pool.shutdown()
    if not args.no_reference:
        cfg = TrainConfig(representation="neat", hours=hours_used, seed=args.seed,
                          params=params, shared=not args.independent)
        res = train(cfg)
        ref = res.total_cycles / CYCLES_PER_HOUR / (res.wall_s / 60.0)
        print("turn-taking on-line trainer (KeepawayGame): "
              f"{res.total_cycles / CYCLES_PER_HOUR:.2f} sim h "
              f"in {res.wall_s:.1f} s = {ref:.1f} sim h / wall min; 700 h would take "
              f"{TARGET_HOURS / ref:.1f} min")
        for path, rate in rates.items():
            print(f"{path}: {rate / ref:.2f}x the turn-taking trainer")
    for path in ("kernel", "kernel-1"):
        if path in rates and "per-cycle" in rates:
            print(f"{path}: {rates[path] / rates['per-cycle']:.2f}x per-cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())
