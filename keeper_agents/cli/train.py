"""`train`: keepers learning in-process on the simulator; `train plot ...` draws curves.

Writes <out>/curve.csv (sim_hours, episode, hold_time_s), <out>/config.json (resolved) and
<out>/checkpoints/keeper_<k>.npz. Example:
    python -m keeper_agents.cli.train --representation cmac --task 3v2 --hours 30 --out runs/c0
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml

from keeper_agents.checkpoint import CheckpointError
from keeper_agents.representations import REGISTRY
from keeper_agents.trainer import TrainConfig, make_task, resolved_config, train
from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.cli.args import (SEED, Parser, add_force, existing_dir, existing_file, fail,
                                   number, task_name)
from keepaway_sim.outputs import check_output_dir


def parse_params(items: list[str]) -> dict:
    """key=value pairs; values parsed as YAML (numbers, lists, null)."""
    params = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--param needs key=value, got {item!r}")
        params[key.strip()] = yaml.safe_load(value)
    return params


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="train", description=__doc__,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--representation", "-r", default="cmac", help=f"one of {sorted(REGISTRY)}")
    p.add_argument("--task", type=task_name, default="3v2", help="NvM, e.g. 3v2 or 4v3")
    p.add_argument("--region-size", type=number("[8, 68]"), default=20.0,
                   help="region side (m)")
    p.add_argument("--physics", default="v9",
                   help="physics preset: v9 or server19 (default %(default)s)")
    p.add_argument("--hours", type=number("(0, 100000]"), default=1.0,
                   help="simulated hours to train")
    p.add_argument("--seed", type=SEED, default=0)
    p.add_argument("--param", "-p", action="append", default=[], metavar="KEY=VALUE",
                   help="representation parameter (repeatable), e.g. alpha=0.1")
    p.add_argument("--params-file", type=existing_file,
                   help="YAML/JSON mapping of representation parameters")
    p.add_argument("--shared", action="store_true", help="one learner shared by all keepers")
    p.add_argument("--population-parallel", action="store_true",
                   help="neat: a whole generation at once in the batched kernel, genome j on "
                        "its own game (keeper_agents.neat_generations)")
    p.add_argument("--no-noise", action="store_true", help="noise-free simulator")
    p.add_argument("--checkpoint-every", type=number("[0, 100000]"), default=0.0,
                   metavar="HOURS", help="also checkpoint every HOURS simulated hours")
    p.add_argument("--init-from", type=existing_dir, help="directory of checkpoints to start from")
    p.add_argument("--evaluate", action="store_true",
                   help="play without learning or exploring (e.g. with --init-from)")
    p.add_argument("--max-wall-minutes", type=number("[0, 1e6]"), default=0.0,
                   help="stop at the first episode end after this wall time (0: no limit)")
    p.add_argument("--out", "-o", default="runs/train",
                   help="output directory (new or empty unless --force)")
    add_force(p)
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "plot":
        from keeper_agents.cli.plot import main as plot_main
        return plot_main(argv[1:])
    args = build_parser().parse_args(argv)
    try:
        params = {}
        if args.params_file:
            try:
                params = yaml.safe_load(Path(args.params_file).read_text()) or {}
            except yaml.YAMLError as e:
                raise ValueError(f"--params-file {args.params_file}: not valid YAML "
                                 f"({str(e).splitlines()[0]})") from None
            except UnicodeDecodeError:
                raise ValueError(f"--params-file {args.params_file}: not a text file") from None
            if not isinstance(params, dict):
                raise ValueError(f"--params-file {args.params_file}: expected a mapping of "
                                 f"parameters, got {type(params).__name__}")
        params.update(parse_params(args.param))
        cfg = TrainConfig(representation=args.representation, task=args.task,
                          region_size_m=args.region_size, physics=args.physics,
                          hours=args.hours, seed=args.seed,
                          params=params, shared=args.shared, noise=not args.no_noise,
                          checkpoint_every_hours=args.checkpoint_every, init_from=args.init_from,
                          evaluate=args.evaluate, max_wall_s=60.0 * args.max_wall_minutes,
                          population_parallel=args.population_parallel)
        if not cfg.init_from:
            resolved_config(cfg)  # validate name and parameters before starting
        make_task(cfg)
        check_output_dir(args.out, [args.init_from, args.params_file], args.force)
        result = train(cfg, args.out, progress=not args.quiet)
    except (ValueError, TypeError, OSError, CheckpointError) as e:
        return fail("train", e)
    summary = {"episodes": int(len(result.hold_time_s)),
               "sim_hours": result.total_cycles / CYCLES_PER_HOUR,
               "final_hold_s": float(result.hold_time_s[-200:].mean())
               if len(result.hold_time_s) else None,
               "sim_hours_per_wall_minute": round(result.hours_per_wall_minute, 2),
               "out": str(Path(args.out))}
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
