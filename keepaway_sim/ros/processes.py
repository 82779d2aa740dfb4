"""Child processes of the bring-up: started in their own session, stopped in order, reaped.

Each child gets SIGTERM if the bring-up itself dies (Linux PR_SET_PDEATHSIG): none outlives it.
"""

from __future__ import annotations

import ctypes
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    except OSError:  # not Linux: children are still stopped by the bring-up's own shutdown
        pass


@dataclass
class Child:
    """One node process: its name, command line, log file and restarts so far."""

    name: str
    module: str
    args: list[str]
    log: Path
    pipe_stdout: bool = False
    proc: subprocess.Popen | None = None
    restarts: int = 0
    given_up: bool = False
    exits: list[int] = field(default_factory=list)

    def start(self) -> None:
        self.log.parent.mkdir(parents=True, exist_ok=True)
        out = open(self.log, "ab")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", self.module, *self.args],
            stdout=subprocess.PIPE if self.pipe_stdout else out, stderr=out,
            start_new_session=True, preexec_fn=_die_with_parent)
        out.close()

    @property
    def pid(self) -> int:
        return self.proc.pid if self.proc else -1

    def running(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def stop(self, timeout_s: float) -> int | None:
        """SIGINT, then SIGKILL after timeout_s; returns the exit code."""
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode
