"""`plot`: learning curves (mean and 95% CI over seeds per block) from trainer CSVs to a PNG."""

from __future__ import annotations

import argparse
import sys

from keeper_agents.curves import plot_curves


def build_parser(prog: str = "plot") -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=prog, description=__doc__)
    p.add_argument("curves", nargs="+", metavar="[LABEL=]CSV",
                   help="curve.csv files; a shared LABEL= groups seeds into one line")
    p.add_argument("--out", "-o", required=True, help="output PNG")
    p.add_argument("--block-hours", type=float, default=1.0, help="block width (sim hours)")
    p.add_argument("--baseline", action="append", default=[], metavar="LABEL=SECONDS",
                   help="horizontal reference line, e.g. hand_coded=10.6")
    p.add_argument("--title", default="")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    groups: dict[str, list[str]] = {}
    try:
        for item in args.curves:
            label, _, path = item.rpartition("=") if "=" in item else ("curve", "", item)
            groups.setdefault(label, []).append(path)
        baselines = {k: float(v) for k, v in (b.split("=", 1) for b in args.baseline)}
        out = plot_curves(groups, args.out, args.block_hours, baselines, args.title)
    except (OSError, ValueError) as e:
        print(f"plot: {e}", file=sys.stderr)
        return 2
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
