"""`ros2 run keepaway recover BAG`: salvage the finished chunks of a bag cut short by a crash."""
from __future__ import annotations

import sys
from pathlib import Path

from keepaway_sim.cli.args import Parser, add_force
from keepaway_sim.outputs import check_output_file
from transfer_tools.bag import BagError, recover
from transfer_tools.bag.recover import default_output


def main(argv: list[str] | None = None) -> int:
    """Recover BAG into OUT (default `<stem>.recovered.mcap`) and say what was recovered."""
    parser = Parser(prog="recover", description=__doc__)
    parser.add_argument("bag", help="the damaged .mcap file")
    parser.add_argument("-o", "--output", help="recovered file (default: BAG.recovered.mcap)")
    add_force(parser)
    args = parser.parse_args(argv)
    try:
        out = args.output or default_output(Path(args.bag))
        check_output_file(out, [args.bag], args.force, option="--output", folder_ok=True)
        report = recover(args.bag, args.output)
    except (BagError, OSError, ValueError) as exc:
        print(f"recover: error: {exc}", file=sys.stderr)
        return 1
    print(report.summary())
    for topic, count in sorted(report.topics.items()):
        print(f"  {topic}: {count}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
