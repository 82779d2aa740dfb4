"""CPU load for the tests: N busy processes competing for the cores with what is tested.

`KEEPAWAY_TEST_LOAD=2 .venv/bin/python -m pytest tests/nodes tests/replay` runs the tests while
two CPU-bound processes keep both cores of a 2-core machine busy (started at session start,
ended at session end, and dying with the test process if it is killed). As a command:
`python tests/load.py 2 -- CMD ARGS...` runs CMD under the same load and returns its exit code.
"""
from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys

BUSY = "while True:\n    pass\n"
ENV = "KEEPAWAY_TEST_LOAD"


def _die_with_parent() -> None:
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class Load:
    """N busy processes (pure Python spin loops, normal priority) until `close`."""

    def __init__(self, n: int):
        if n < 0:
            raise ValueError(f"load must be >= 0 processes, got {n}")
        self.procs = [subprocess.Popen([sys.executable, "-c", BUSY], preexec_fn=_die_with_parent)
                      for _ in range(n)]

    def close(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                p.kill()
        for p in self.procs:
            p.wait()
        self.procs = []

    def __enter__(self) -> "Load":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def from_env() -> Load | None:
    """A Load of KEEPAWAY_TEST_LOAD processes, or None when unset/0; ValueError if bad."""
    value = os.environ.get(ENV, "").strip()
    if not value:
        return None
    try:
        n = int(value)
    except ValueError:
        raise ValueError(f"{ENV} must be a whole number of processes, got {value!r}") from None
    return Load(n) if n else None


def main(argv: list[str]) -> int:
    if len(argv) < 3 or argv[1] != "--" or not argv[0].isdigit():
        print("usage: python tests/load.py N -- COMMAND [ARGS...]", file=sys.stderr)
        return 2
    with Load(int(argv[0])):
        return subprocess.call(argv[2:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
