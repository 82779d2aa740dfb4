"""Simulator throughput: simulated cycles per wall-clock second, hand-coded keepers.

Usage: python benchmarks/sim_throughput.py [--seconds 2] [--repeats 5] [--games 64]
                                         [--perception server,full] [--tasks 3v2,4v3,5v4]
Measures (1) the per-cycle Python API (KeepawayGame + make_policy, as the trainer drives it),
(2) the batched kernel with one game, (3) B games serial and (4) B games on numba threads, for
3v2, 4v3 and 5v4; each as mean +- 95% CI over repeats, per wall-clock second and per CPU
second of this process (the latter is what an unshared core gives; on a loaded machine the
wall figure is lower), plus CPU microseconds per cycle, for each perception mode asked for
(KeepawayParams.perception). Also the cold JIT compile time (fresh cache directory, in a
subprocess).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from keepaway_sim import BatchedGames, KeepawayGame, KeepawayParams, TaskConfig, make_policy
from keepaway_sim.curve_stats import sample_mean_ci

TASKS = {"3v2": TaskConfig(3, 2), "4v3": TaskConfig(4, 3), "5v4": TaskConfig(5, 4)}


def per_cycle_api(task: TaskConfig, seconds: float, seed: int,
                  behaviour: KeepawayParams) -> tuple[float, float]:
    """(cycles per wall second, cycles per CPU second) of the trainer-style Python loop."""
    game = KeepawayGame(task, seed=seed, behaviour=behaviour)
    pol = make_policy("hand_coded", task)
    game.step({})
    cycles = 0
    t0, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        for _ in range(1000):
            r = game.step({k: pol(game.state(k)) for k in game.deciding_keepers()})
            if r.done:
                game.reset()
        cycles += 1000
    return cycles / (time.perf_counter() - t0), cycles / (time.process_time() - c0)


def batched(task: TaskConfig, n_games: int, parallel: bool, seconds: float,
            seed: int, behaviour: KeepawayParams) -> tuple[float, float]:
    """(cycles per wall second, cycles per CPU second, all threads) of BatchedGames.run."""
    games = BatchedGames(task, n_games, seed=seed, parallel=parallel, behaviour=behaviour)
    games.run("hand_coded", 20)
    chunk = max(50, int(20000 / n_games))
    before = games.total_cycles
    t0, c0 = time.perf_counter(), time.process_time()
    while time.perf_counter() - t0 < seconds:
        games.run("hand_coded", chunk)
    done = games.total_cycles - before
    return done / (time.perf_counter() - t0), done / (time.process_time() - c0)


def mean_ci(xs: list[float]) -> tuple[float, float]:
    mean, half, _ = sample_mean_ci(xs)
    return mean, (0.0 if np.isnan(half) else half)


def cold_compile_seconds() -> float:
    """Import + first KeepawayGame step + first batched run with an empty numba cache."""
    code = ("import time; t=time.perf_counter(); import keepaway_sim as k; "
            "g=k.KeepawayGame(); g.step({}); g.state(0); k.BatchedGames(n_games=2).run("
            "'hand_coded', 5); print(time.perf_counter()-t)")
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                             text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=2.0, help="per measurement")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--games", type=int, default=64, help="games in the batched rows")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--skip-compile", action="store_true")
    p.add_argument("--physics", default="v9", help="physics preset (default %(default)s)")
    p.add_argument("--perception", default="server,full",
                   help="comma-separated KeepawayParams.perception modes to measure")
    p.add_argument("--tasks", default="3v2,4v3,5v4", help="comma-separated, of 3v2,4v3,5v4")
    args = p.parse_args(argv)
    try:
        behaviours = [KeepawayParams(perception=x) for x in args.perception.split(",")]
        tasks = [TASKS[t] for t in args.tasks.split(",")]
    except (ValueError, KeyError) as exc:
        p.error(f"bad --perception or --tasks: {exc}")
    import numba

    print(f"numba threads {numba.get_num_threads()}, {args.repeats} repeats x "
          f"{args.seconds:g} s each, physics {args.physics}, os.getloadavg() = {os.getloadavg()}")
    if not args.skip_compile:
        print(f"cold JIT compile (import + first step + first batched run): "
              f"{cold_compile_seconds():.1f} s")
    modes = [("per-cycle API (KeepawayGame + policy)", lambda t, b: per_cycle_api(
        t, args.seconds, args.seed, b)),
        ("batched kernel, 1 game", lambda t, b: batched(t, 1, False, args.seconds, args.seed,
                                                         b)),
        (f"batched kernel, {args.games} games, serial",
         lambda t, b: batched(t, args.games, False, args.seconds, args.seed, b)),
        (f"batched kernel, {args.games} games, parallel",
         lambda t, b: batched(t, args.games, True, args.seconds, args.seed, b))]
    print("| mode | perception | task | cycles per wall s | cycles per CPU s | CPU us per cycle |")
    print("|---|---|---|---|---|---|")
    for label, fn in modes:
        for base in tasks:
            task = TaskConfig(base.n_keepers, base.n_takers, base.region_size_m, args.physics)
            for beh in behaviours:
                pairs = [fn(task, beh) for _ in range(args.repeats)]
                mw, hw = mean_ci([w for w, _ in pairs])
                mc, hc = mean_ci([c for _, c in pairs])
                print(f"| {label} | {beh.perception} | {task.name} | {mw:,.0f} +- {hw:,.0f} | "
                      f"{mc:,.0f} +- {hc:,.0f} | {1e6 / mc:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
