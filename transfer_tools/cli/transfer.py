"""`ros2 run keepaway transfer`: Complexification / Offline RT from an experience bag.

Reads the bag (filters: agent, episodes, last N), trains the target offline with the chosen
method, reports the fit and writes a checkpoint that a keeper loads at start or by swap.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from keeper_agents.representations.registry import REGISTRY
from keepaway_sim.cli.args import SEED, Parser, add_force, number, task_name
from keepaway_sim.outputs import check_output_file
from transfer_tools.cli.common import episode_range, json_dict, run_cli
from transfer_tools.experience.table import read_experience
from transfer_tools.methods.registry import METHODS
from transfer_tools.methods.offline_run import TransferSpec, check_spec, run_transfer


def parser() -> argparse.ArgumentParser:
    """The transfer command line."""
    p = Parser(prog="transfer", description=__doc__)
    p.add_argument("--method", required=True, help=f"one of {sorted(METHODS)}")
    p.add_argument("--bag", help="experience bag (.mcap or bag folder)")
    p.add_argument("--source", help="source checkpoint (needed by complexify) or the source "
                                    "representation's name (checked against the bag)")
    p.add_argument("--target", required=True, help=f"target representation: {sorted(REGISTRY)}")
    p.add_argument("--target-params", type=json_dict, default={},
                   help="target parameters as JSON")
    p.add_argument("--target-task", type=task_name, help="target task (default: the experience's task)")
    p.add_argument("--region-size", type=number("[8, 68]"), help="target region side (m)")
    p.add_argument("--params", type=json_dict, default={}, help="method parameters as JSON")
    p.add_argument("--mapping", help="inter-task mapping file or bundled name (task methods)")
    p.add_argument("--agent", action="append", help="only these agents' experience")
    p.add_argument("--episodes", type=episode_range, help="episode range FIRST:LAST")
    p.add_argument("--last", type=number("[1, 1e12]", integer=True),
                   help="only the last N tuples")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the target")
    p.add_argument("--out", required=True, help="checkpoint to write (.npz; new unless --force)")
    add_force(p)
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def _progress(enabled: bool, label: str):
    state: dict = {}

    def update(step: int, total: int, info: dict) -> None:
        if not enabled:
            return
        if "bar" not in state:
            from tqdm import tqdm
            state["bar"] = tqdm(total=total, desc=label, unit="step", file=sys.stdout)
        bar = state["bar"]
        bar.update(1)
        bar.set_postfix({k: f"{v:.4g}" for k, v in info.items()})
        if step == total:
            bar.close()
    return update


def main(argv: list[str] | None = None) -> int:
    """Run one transfer and write the target checkpoint."""
    args = parser().parse_args(argv)

    def body() -> int:
        spec = TransferSpec(method=args.method, target=args.target,
                            target_params=args.target_params, target_task=args.target_task or "",
                            region_size_m=args.region_size or 0.0, params=args.params,
                            mapping=args.mapping or "", source=args.source or "", seed=args.seed)
        check_spec(spec)
        source_file = args.source if args.source and Path(args.source).suffix == ".npz" else None
        if source_file and not Path(source_file).is_file():
            raise ValueError(f"--source {source_file}: no such checkpoint file")
        mapping_file = args.mapping if args.mapping and Path(args.mapping).exists() else None
        check_output_file(args.out, [args.bag, source_file, mapping_file], args.force)
        exp = None
        if args.bag:
            exp = read_experience(args.bag, args.agent, args.episodes, args.last)
            used = sorted(set(exp.representation[exp.decisions].tolist()))
            print(f"read {args.bag}: {exp.summary()}; acted: {', '.join(used)}")
        label = f"{args.method} -> {args.target}"
        result = run_transfer(spec, exp, args.bag or "", print, _progress(not args.quiet, label))
        path = result.target.save(args.out)  # a temporary name, renamed into place
        print(f"wrote checkpoint {path} ({result.target.name}, task {result.target.task.name})")
        return 0

    return run_cli("transfer", body)


if __name__ == "__main__":
    sys.exit(main())
