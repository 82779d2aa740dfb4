#!/usr/bin/env bash
# Run the test suite, set-up included: scripts/setup.sh (quick when nothing changed), then pytest.
# Extra arguments go to pytest, e.g. `scripts/test.sh tests/sim -x`.
#
# The conformance tests (tests/conformance) check the package with the real ROS 2 tools (ros2cli,
# launch) from the vendored bundle (../shared/vendor beside the clone, or KEEPAWAY_ROS2_TOOLS_BUNDLE):
# they go into a venv of their own (build/ros2-tools-venv, made by the same set-up), so the user's
# .venv keeps the minimal `ros2` and the product never needs them. Without the bundle (or with
# KEEPAWAY_NO_ROS2_TOOLS=1) those tests are skipped and say why.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
VENV=${KEEPAWAY_VENV:-$ROOT/.venv}
bash "$ROOT/scripts/setup.sh"

find_bundle() {
  local dir
  for dir in ${KEEPAWAY_ROS2_TOOLS_BUNDLE:-} "$ROOT/../shared/vendor" "$ROOT/../../shared/vendor"; do
    [[ -f $dir/install-ros2-tools.sh ]] && { (cd "$dir" && pwd); return; }
  done
  return 0
}
if [[ ${KEEPAWAY_NO_ROS2_TOOLS:-0} != 1 ]]; then
  BUNDLE=$(find_bundle)
  if [[ -n $BUNDLE ]]; then
    TOOLS_VENV=${KEEPAWAY_ROS2_TOOLS_VENV:-$ROOT/build/ros2-tools-venv}
    echo "test: real ROS 2 tools from $BUNDLE into $TOOLS_VENV"
    KEEPAWAY_VENV=$TOOLS_VENV KEEPAWAY_NO_RAY=1 bash "$ROOT/scripts/setup.sh"
    bash "$BUNDLE/install-ros2-tools.sh" "$TOOLS_VENV"
    export KEEPAWAY_ROS2_TOOLS_VENV=$TOOLS_VENV
  else
    echo "test: no ROS 2 tools bundle (../shared/vendor): conformance tests will be skipped"
  fi
fi
# The multi-host tests (tests/multihost) make test hosts from network namespaces: root and
# iproute2 (`ip`, `tc`, `bridge`). As root on Debian, install iproute2 when it is missing.
if [[ $(id -u) == 0 ]] && ! command -v ip >/dev/null && command -v apt-get >/dev/null; then
  echo "test: installing iproute2 for the multi-host tests"
  apt-get update -qq && apt-get install -y -qq iproute2 >/dev/null
fi
cd "$ROOT"
# Compile the simulator's kernels once (a no-op when cached), not in every worker at the same time.
"$VENV/bin/python" -c "from keepaway_sim.kernel_cache import main; main()"
# The files run on KEEPAWAY_TEST_WORKERS pytest-xdist workers (default 4: a ROS test mostly waits
# on its nodes, so four keep two cores busy), each file on one worker so that its module fixtures
# (a graph of nodes, test hosts) start once, the longest files first (tests/conftest.py;
# --no-loadscope-reorder: xdist would otherwise hand out the files with most tests first).
# KEEPAWAY_TEST_WORKERS=0: one process, in order.
# --durations: the slowest tests, printed at the end, to keep the suite within its budget.
exec "$VENV/bin/python" -m pytest -n "${KEEPAWAY_TEST_WORKERS:-4}" --dist loadfile --no-loadscope-reorder \
  --durations=25 "$@"
