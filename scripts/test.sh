#!/usr/bin/env bash
# Run the test suite, set-up included: scripts/setup.sh (quick when nothing changed), then pytest.
# Extra arguments go to pytest, e.g. `scripts/test.sh tests/sim -x`.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
VENV=${KEEPAWAY_VENV:-$ROOT/.venv}
bash "$ROOT/scripts/setup.sh"
cd "$ROOT"
exec "$VENV/bin/python" -m pytest "$@"
