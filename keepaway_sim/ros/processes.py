"""Child processes of the bring-up: started in their own session, stopped in order, reaped.

Each child gets SIGTERM if the bring-up itself dies (Linux PR_SET_PDEATHSIG): none outlives it.
The bring-up itself ends with a `ros2` launcher that started it (the real `ros2 run` and `ros2
launch` die on SIGTERM without passing it on): see end_with_ros2_parent.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

PR_SET_PDEATHSIG = 1


def _set_parent_death_signal(sig: int) -> bool:
    """Ask Linux to send sig to this process when its parent ends; False where unsupported."""
    try:
        return ctypes.CDLL("libc.so.6", use_errno=True).prctl(PR_SET_PDEATHSIG, int(sig)) == 0
    except (OSError, AttributeError):
        return False


def _die_with_parent() -> None:
    # In the child between fork and exec; not Linux: the bring-up's own shutdown still stops it.
    _set_parent_death_signal(signal.SIGTERM)


def command_line(pid: int) -> list[str]:
    """The argv of process pid ([] if it is gone or unreadable)."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        return []


def is_ros2_command(argv: list[str]) -> bool:
    """argv runs the `ros2` command (directly, or as the script of its interpreter)."""
    return any(os.path.basename(a) == "ros2" for a in argv[:2])


def end_with_ros2_parent(sig: int = signal.SIGTERM) -> bool:
    """If a `ros2` command started this process, get sig when it ends; True if so.

    The real `ros2 run` waits for its child but dies on SIGTERM without passing it on, and so does
    `ros2 launch`; its child would run on, orphaned. Any other parent (a shell, nohup, a
    supervisor) is left to decide: a terminal that closes sends SIGHUP anyway.
    """
    parent = os.getppid()
    if not is_ros2_command(command_line(parent)) or not _set_parent_death_signal(sig):
        return False
    if os.getppid() != parent:  # it ended before the request took effect
        os.kill(os.getpid(), sig)
    return True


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
