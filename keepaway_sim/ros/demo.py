"""`ros2 run keepaway demo`: 3v2 keepers learning over ROS in lockstep, recorded to MCAP.

Runs the bring-up with a short preset (three cmac keeper processes, one simulated hour, cmac
step size alpha 0.5 instead of the published 0.125 so the rise shows within the hour, recorder
on) and prints the summary: episodes, hold time trend, bag path, topics and message counts.
Any bring-up option given overrides the preset (e.g. --hours 0.2, --out DIR).
"""

from __future__ import annotations

import sys

from keepaway_sim.ros import bringup

PRESET = ["--task", "3v2", "--representation", "cmac", "--params", '{"alpha": 0.5}',
          "--mode", "lockstep", "--hours", "1", "--seed", "1", "--record"]


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if "-h" in argv or "--help" in argv:
        print(__doc__.strip() + "\n\nOptions as for bringup:\n")
    return bringup.main([*PRESET, *argv], prog="demo")


if __name__ == "__main__":
    sys.exit(main())
