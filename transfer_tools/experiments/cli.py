"""`experiment`: run a transfer scenario's trials, resumably, and write curves, summary, figure.

    ros2 run keepaway experiment ort_task_transfer --quick --out runs/exp/ort_task_quick
    ros2 run keepaway experiment my_scenario.yaml --trials 4 --workers 2 --out runs/exp/mine
    ros2 run keepaway experiment complexification --ray local --out runs/exp/cx
Shipped scenarios: complexification, ort_value_value, ort_policy_value, ort_value_policy,
ort_task_transfer. Rerunning with the same --out continues from the finished trials.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from pathlib import Path

from keepaway_sim.cli.args import SEED, Parser, fail, number
from keepaway_sim.outputs import check_output_dir
from transfer_tools.experiments.config import load, scenario_names, validate


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="experiment", description=__doc__,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario", help=f"a shipped scenario {scenario_names()} or a .yaml path")
    p.add_argument("--out", "-o", required=True,
                   help="results directory: new, empty, or an earlier run of the same scenario "
                        "(continued; another scenario's or other files are refused)")
    p.add_argument("--quick", action="store_true", help="the scenario's small CI variant")
    p.add_argument("--trials", type=number("[1, 100000]", integer=True),
                   help="override the number of trials")
    p.add_argument("--seed", type=SEED, help="override the base seed")
    p.add_argument("--champion-episodes", type=number("[0, 1000000]", integer=True),
                   metavar="N", help="override the scenario's champion_episodes: neat targets "
                   "plot each generation's champion over N greedy episodes (the paper: 1000; "
                   "0: the on-line episodes)")
    p.add_argument("--workers", type=number("[1, 4096]", integer=True),
                   default=os.cpu_count() or 1,
                   help="parallel trials (1 = in this process); default: all cores")
    p.add_argument("--ray", metavar="ADDRESS|local",
                   help="run trials as Ray tasks on a cluster (or a local Ray instance)")
    p.add_argument("--limit", type=number("[1, 1e9]", integer=True), metavar="N",
                   help="run at most N unfinished trials, then stop (continue later)")
    p.add_argument("--partial", action="store_true",
                   help="if trials remain, summarise the finished ones (marked partial)")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        sc = load(args.scenario, quick=args.quick)
        scenario_file = args.scenario if Path(args.scenario).suffix else None
        # continuing a run is what --out means here; only a file or an input is refused
        check_output_dir(args.out, [scenario_file], option="--out", resume=True)
        out = Path(args.out)
        if out.is_dir() and any(out.iterdir()) and not (out / "config.yaml").is_file():
            raise ValueError(f"--out {out}: already holds files but no experiment's "
                             f"config.yaml (not an earlier run to continue); choose a new or "
                             f"empty folder")
        overrides = {k: v for k, v in (("trials", args.trials), ("seed", args.seed),
                                       ("champion_episodes", args.champion_episodes))
                     if v is not None}
        if overrides:
            sc = validate(dataclasses.replace(sc, **overrides))
        from transfer_tools.experiments.runner import run
        outcome = run(sc, args.out, quick=args.quick, workers=args.workers,
                      ray_address=args.ray, limit=args.limit, progress=not args.quiet,
                      partial=args.partial)
    except (ValueError, TypeError, OSError) as e:
        return fail("experiment", e)
    line = {"scenario": sc.name, "out": str(outcome.out), "ran": outcome.ran,
            "skipped": outcome.skipped, "remaining": outcome.remaining}
    if outcome.summary is not None:
        line["partial"] = outcome.summary["partial"]
        line["claims"] = [c["verdict"] for c in outcome.summary["claims"]]
    print(json.dumps(line))
    return 0


if __name__ == "__main__":
    sys.exit(main())
