"""`ros2 run keepaway recover BAG`: salvage the finished chunks of a bag cut short by a crash."""
from __future__ import annotations

import argparse
import sys

from transfer_tools.bag import BagError, recover


def main(argv: list[str] | None = None) -> int:
    """Recover BAG into OUT (default `<stem>.recovered.mcap`) and say what was recovered."""
    parser = argparse.ArgumentParser(prog="recover", description=__doc__)
    parser.add_argument("bag", help="the damaged .mcap file")
    parser.add_argument("-o", "--output", help="recovered file (default: BAG.recovered.mcap)")
    args = parser.parse_args(argv)
    try:
        report = recover(args.bag, args.output)
    except (BagError, OSError) as exc:
        print(f"recover: error: {exc}", file=sys.stderr)
        return 1
    print(report.summary())
    for topic, count in sorted(report.topics.items()):
        print(f"  {topic}: {count}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
