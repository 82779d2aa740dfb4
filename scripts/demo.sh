#!/usr/bin/env bash
# The main job, set-up included: scripts/setup.sh (quick when nothing changed), then the demo:
# 3v2 cmac keepers learning over ROS 2 in lockstep (one process each) for one simulated hour,
# recorded to an MCAP bag under runs/, then a summary. Extra arguments go to `ros2 run keepaway
# demo` (any bringup option, e.g. --hours 0.5 --out runs/mine).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
VENV=${KEEPAWAY_VENV:-$ROOT/.venv}
bash "$ROOT/scripts/setup.sh"
cd "$ROOT"
exec "$VENV/bin/ros2" run keepaway demo "$@"
