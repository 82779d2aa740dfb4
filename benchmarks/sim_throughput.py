"""Simulator throughput: simulated cycles per wall-clock second, hand-coded keepers.

Usage: python benchmarks/sim_throughput.py [--seconds 2] [--repeats 5] [--games 64]
                                         [--perception server,full] [--tasks 3v2,4v3,5v4]
                                         [--modes api,one,serial,parallel] [--baseline DIR]
Measures (1) the per-cycle Python API (KeepawayGame + make_policy, as the trainer drives it),
(2) the batched kernel with one game, (3) B games serial and (4) B games on numba threads, for
3v2, 4v3 and 5v4; each as mean +- 95% CI over repeats, per wall-clock second and per CPU
second of this process (the latter is what an unshared core gives; on a loaded machine the
wall figure is lower), plus CPU microseconds per cycle, for each perception mode asked for
(KeepawayParams.perception). Also the cold JIT compile time (fresh cache directory, in a
subprocess).
--baseline DIR (a source tree, e.g. `git archive REV | tar -x -C DIR`): before/after in one run;
the baseline's keepaway_sim and this tree's each run in a worker process of their own and
measure in turn, repeat by repeat, and each row gets the ratio this tree / baseline.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from keepaway_sim import BatchedGames, KeepawayGame, KeepawayParams, TaskConfig, make_policy
from keepaway_sim.curve_stats import sample_mean_ci

TASKS = {"3v2": TaskConfig(3, 2), "4v3": TaskConfig(4, 3), "5v4": TaskConfig(5, 4)}
MODES = ("api", "one", "serial", "parallel")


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


def measure(mode: str, task: TaskConfig, beh: KeepawayParams, args) -> tuple[float, float]:
    """(cycles per wall s, cycles per CPU s) of one measurement of a mode (MODES)."""
    if mode == "api":
        return per_cycle_api(task, args.seconds, args.seed, beh)
    n_games = 1 if mode == "one" else args.games
    return batched(task, n_games, mode == "parallel", args.seconds, args.seed, beh)


def mode_label(mode: str, games: int) -> str:
    return {"api": "per-cycle API (KeepawayGame + policy)", "one": "batched kernel, 1 game",
            "serial": f"batched kernel, {games} games, serial",
            "parallel": f"batched kernel, {games} games, parallel"}[mode]


def worker(args) -> int:
    """--worker: measure what each stdin line asks (mode task perception), one JSON per line."""
    import keepaway_sim

    print(json.dumps({"keepaway_sim": keepaway_sim.__file__}), flush=True)
    for line in sys.stdin:
        mode, name, perception = line.split()
        base = TASKS[name]
        task = TaskConfig(base.n_keepers, base.n_takers, base.region_size_m, args.physics)
        print(json.dumps(measure(mode, task, KeepawayParams(perception=perception), args)),
              flush=True)
    return 0


def compare(args, modes, tasks, perceptions) -> int:
    """--baseline: the baseline tree and this tree measured alternately, in two workers."""
    here = str(Path(__file__).resolve().parents[1])
    trees = {"baseline": str(Path(args.baseline).resolve()), "this tree": here}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", "--seconds",
           str(args.seconds), "--games", str(args.games), "--seed", str(args.seed),
           "--physics", args.physics]
    workers = {}
    for name, tree in trees.items():
        env = dict(os.environ, PYTHONPATH=tree)
        workers[name] = subprocess.Popen(cmd, cwd=tree, env=env, stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, text=True)
    try:
        for name, w in workers.items():
            where = json.loads(w.stdout.readline())["keepaway_sim"]
            if not where.startswith(trees[name]):
                raise SystemExit(f"sim_throughput: the {name} worker imported {where}, not "
                                 f"from {trees[name]}")
            print(f"{name}: {where}")
        print("| mode | perception | task | baseline cycles per CPU s | this tree cycles per CPU "
              "s | this tree / baseline (median of pairs) | CPU us per cycle, this tree |")
        print("|---|---|---|---|---|---|---|")
        for mode in modes:
            for name in tasks:
                for perception in perceptions:
                    cpu = {k: [] for k in workers}
                    for _ in range(args.repeats):
                        for k, w in workers.items():  # alternately, repeat by repeat
                            w.stdin.write(f"{mode} {name} {perception}\n")
                            w.stdin.flush()
                            cpu[k].append(json.loads(w.stdout.readline())[1])
                    ratio = float(np.median([b / a for a, b in zip(cpu["baseline"],
                                                                   cpu["this tree"])]))
                    (mb, hb), (mt, ht) = mean_ci(cpu["baseline"]), mean_ci(cpu["this tree"])
                    print(f"| {mode_label(mode, args.games)} | {perception} | {name} | "
                          f"{mb:,.0f} +- {hb:,.0f} | {mt:,.0f} +- {ht:,.0f} | {ratio:.1f} | "
                          f"{1e6 / mt:.2f} |", flush=True)
    finally:
        for w in workers.values():
            w.stdin.close()
            w.wait(timeout=60)
    print(f"load average at the end: {os.getloadavg()}")
    return 0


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
    p.add_argument("--modes", default=",".join(MODES),
                   help="comma-separated, of %(default)s (api = the per-cycle API, one = the "
                        "batched kernel with 1 game, serial/parallel = --games games)")
    p.add_argument("--baseline", metavar="DIR",
                   help="before/after: measure the source tree DIR and this tree alternately")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.worker:
        return worker(args)
    try:
        behaviours = [KeepawayParams(perception=x) for x in args.perception.split(",")]
        tasks = [TASKS[t] for t in args.tasks.split(",")]
        modes = args.modes.split(",")
        bad = [x for x in modes if x not in MODES]
        if bad:
            raise ValueError(f"unknown mode {bad[0]!r}")
    except (ValueError, KeyError) as exc:
        p.error(f"bad --perception, --tasks or --modes: {exc}")
    import numba

    print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores, "
          f"numba threads {numba.get_num_threads()}, {args.repeats} repeats x "
          f"{args.seconds:g} s each, physics {args.physics}, os.getloadavg() = {os.getloadavg()}")
    if args.baseline:
        return compare(args, modes, args.tasks.split(","), args.perception.split(","))
    if not args.skip_compile:
        print(f"cold JIT compile (import + first step + first batched run): "
              f"{cold_compile_seconds():.1f} s")
    print("| mode | perception | task | cycles per wall s | cycles per CPU s | CPU us per cycle |")
    print("|---|---|---|---|---|---|")
    for mode in modes:
        for base in tasks:
            task = TaskConfig(base.n_keepers, base.n_takers, base.region_size_m, args.physics)
            for beh in behaviours:
                pairs = [measure(mode, task, beh, args) for _ in range(args.repeats)]
                mw, hw = mean_ci([w for w, _ in pairs])
                mc, hc = mean_ci([c for _, c in pairs])
                print(f"| {mode_label(mode, args.games)} | {beh.perception} | {task.name} | "
                      f"{mw:,.0f} +- {hw:,.0f} | {mc:,.0f} +- {hc:,.0f} | {1e6 / mc:.2f} |",
                      flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
