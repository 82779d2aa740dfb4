"""`plot`: learning curves (mean and 95% CI over seeds per block) from trainer CSVs to a PNG."""

from __future__ import annotations

import sys

from keepaway_sim.cli.args import Parser, add_force, fail, number
from keepaway_sim.outputs import atomic_path, check_output_file
from keepaway_sim.validation import parse_number
from keeper_agents.curves import plot_curves, read_curve


def build_parser(prog: str = "plot") -> Parser:
    p = Parser(prog=prog, description=__doc__)
    p.add_argument("curves", nargs="+", metavar="[LABEL=]CSV",
                   help="curve.csv files; a shared LABEL= groups seeds into one line")
    p.add_argument("--out", "-o", required=True,
                   help="output PNG (never one of the CSVs; an existing one needs --force)")
    p.add_argument("--block-hours", type=number("(0, 1e5]"), default=1.0,
                   help="block width (sim hours)")
    p.add_argument("--baseline", action="append", default=[], metavar="LABEL=SECONDS",
                   help="horizontal reference line, e.g. hand_coded=10.6")
    p.add_argument("--title", default="")
    add_force(p)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    groups: dict[str, list[str]] = {}
    try:
        for item in args.curves:
            label, _, path = item.rpartition("=") if "=" in item else ("curve", "", item)
            groups.setdefault(label, []).append(path)
        baselines = {}
        for b in args.baseline:
            label, sep, value = b.partition("=")
            if not sep or not label:
                raise ValueError(f"--baseline {b!r}: expected LABEL=SECONDS")
            baselines[label] = parse_number(value, f"--baseline {label}", "[0, inf)")
        inputs = [p for paths in groups.values() for p in paths]
        check_output_file(args.out, inputs, args.force)
        for path in inputs:  # every input readable before anything is created
            read_curve(path)
        with atomic_path(args.out) as tmp:
            plot_curves(groups, tmp, args.block_hours, baselines, args.title)
    except (OSError, ValueError) as e:
        return fail("plot", e)
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
