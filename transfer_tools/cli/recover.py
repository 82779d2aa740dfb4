"""`ros2 run keepaway recover BAG`: salvage every intact chunk of a damaged or unfinished bag."""
from __future__ import annotations

import sys
from pathlib import Path

from keepaway_sim.cli.args import Parser, add_force
from keepaway_sim.outputs import check_output_file
from transfer_tools.bag import BagError, recover
from transfer_tools.bag.recover import default_output


def main(argv: list[str] | None = None) -> int:
    """Recover BAG into OUT (default beside it) and say what was recovered and skipped."""
    parser = Parser(prog="recover", description=__doc__)
    parser.add_argument("bag", help="the damaged bag: a bag directory or a .mcap file")
    parser.add_argument("-o", "--output",
                        help="recovered bag: a directory (rosbag2 bag with metadata.yaml) or "
                             "a .mcap file (default: BAG.recovered[.mcap] beside BAG)")
    add_force(parser)
    args = parser.parse_args(argv)
    try:
        out = args.output or default_output(Path(args.bag))
        check_output_file(out, [args.bag], args.force, option="--output", folder_ok=True)
        report = recover(args.bag, args.output, force=args.force)
    except (BagError, OSError, ValueError) as exc:
        text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"recover: error: {text}", file=sys.stderr)
        return 1
    print(report.summary())
    for line in report.skipped_lines():
        print(f"  {line}")
    for topic, count in sorted(report.topics.items()):
        print(f"  {topic}: {count}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
