"""The real ROS 2 tools (ros2cli, launch) for tests: their venv, and `ros2 ...` run from it.

scripts/test.sh installs the vendored tools (../shared/vendor) into a venv of their own
(build/ros2-tools-venv, made by scripts/setup.sh: keepaway, keepaway_msgs, the same wheels) and
exports KEEPAWAY_ROS2_TOOLS_VENV. Commands run with the environment that `source
VENV/bin/activate` gives (nothing set by hand: that is what a user gets) plus this test run's
ROS_DOMAIN_ID and localhost discovery. Without the tools, `skip_reason()` says why.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_VENV = ROOT / "build" / "ros2-tools-venv"
ROS2CLI_MARK = "from ros2cli.cli import main"  # what ros2cli's bin/ros2 holds (vendor README)

# Set by the test venv's Python for itself; must not leak into another venv's processes (the
# wheels' bootstrapper would skip setting that venv's library path).
_BOOTSTRAP_GUARD = "_ROS_WHEELS_BOOTSTRAP_COMPLETE"


def is_real_ros2(path: Path) -> bool:
    try:
        return ROS2CLI_MARK in path.read_text(errors="replace")
    except OSError:
        return False


def tools_venv() -> Path | None:
    """The venv with the real tools, or None."""
    venv = Path(os.environ.get("KEEPAWAY_ROS2_TOOLS_VENV") or DEFAULT_VENV)
    return venv if is_real_ros2(venv / "bin" / "ros2") else None


def skip_reason() -> str:
    wanted = os.environ.get("KEEPAWAY_ROS2_TOOLS_VENV")
    if wanted:
        return f"KEEPAWAY_ROS2_TOOLS_VENV={wanted} holds no ros2cli"
    return (f"the real ROS 2 tools are not installed ({DEFAULT_VENV} holds no ros2cli): "
            "scripts/test.sh installs them when the bundle ../shared/vendor exists")


def clean_environ(base: dict[str, str] | None = None) -> dict[str, str]:
    """base (default os.environ) without what this test venv's Python put in for itself and
    without any ROS install space: what a user's fresh shell holds."""
    env = dict(os.environ if base is None else base)
    env.pop(_BOOTSTRAP_GUARD, None)
    env.pop("VIRTUAL_ENV", None)
    for var in ("AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH", "ROS_DISTRO", "ROS_VERSION",
                "ROS_PYTHON_VERSION", "PYTHONPATH"):
        env.pop(var, None)
    mine = str(Path(sys.prefix).resolve())
    for var in ("LD_LIBRARY_PATH", "PATH"):
        parts = [p for p in env.get(var, "").split(os.pathsep)
                 if p and not str(Path(p).resolve()).startswith(mine + os.sep)]
        env[var] = os.pathsep.join(parts)
    if not env["LD_LIBRARY_PATH"]:
        del env["LD_LIBRARY_PATH"]
    return env


def activated_environ(venv: Path, base: dict[str, str] | None = None) -> dict[str, str]:
    """The environment after `source VENV/bin/activate` in a shell started with clean_environ."""
    out = subprocess.run(["bash", "-c", f'source "{venv}/bin/activate" && env -0'],
                         env=clean_environ(base), capture_output=True, check=True, timeout=60)
    pairs = (item.split(b"=", 1) for item in out.stdout.split(b"\0") if b"=" in item)
    env = {k.decode(): v.decode() for k, v in pairs}
    env.pop("_", None)
    return env


@dataclass
class Ros2:
    """Runs `ros2 ...` of one venv in its activated environment (this run's ROS domain)."""

    venv: Path
    env: dict[str, str] = field(default_factory=dict)

    def __post_init__(self):
        if not self.env:
            self.env = activated_environ(self.venv)
        for var in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE"):
            if var in os.environ:
                self.env[var] = os.environ[var]

    @property
    def exe(self) -> str:
        return str(self.venv / "bin" / "ros2")

    def __call__(self, *args: str, timeout: float = 120, env: dict | None = None,
                 **kwargs) -> subprocess.CompletedProcess:
        """`ros2 ARGS`; its result (stdout/stderr as text). Never raises on a failing command."""
        return subprocess.run([self.exe, *args], capture_output=True, text=True,
                              timeout=timeout, env={**self.env, **(env or {})}, **kwargs)

    def until(self, args: list[str], ok, timeout_s: float = 120,
              per_call_s: float = 60) -> subprocess.CompletedProcess:
        """Repeat `ros2 ARGS` until ok(result) (discovery on a loaded machine); the last result.

        Fails with the last output when timeout_s passes without success.
        """
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                result = self(*args, timeout=per_call_s)
            except subprocess.TimeoutExpired as e:
                result = subprocess.CompletedProcess(e.cmd, -1, e.stdout or "", e.stderr or "")
                if isinstance(result.stdout, bytes):
                    result.stdout = result.stdout.decode(errors="replace")
                    result.stderr = (result.stderr or b"").decode(errors="replace")
            if ok(result):
                return result
            if time.monotonic() > deadline:
                raise AssertionError(f"`ros2 {' '.join(args)}` did not succeed in {timeout_s} s; "
                                     f"last rc {result.returncode}\nstdout: {result.stdout}\n"
                                     f"stderr: {result.stderr}")
            time.sleep(1.0)

    def popen(self, *args: str, log: Path, env: dict | None = None, **kwargs) -> subprocess.Popen:
        """Start `ros2 ARGS` in a new session (its own process group, SIGINT not ignored), output
        to log. Stop it with stop(); Processes does that for every process it starts."""
        out = open(log, "ab")
        try:
            return subprocess.Popen([self.exe, *args], stdout=out, stderr=subprocess.STDOUT,
                                    env={**self.env, **(env or {})}, start_new_session=True,
                                    **kwargs)
        finally:
            out.close()

    def daemon_stop(self) -> None:
        self("daemon", "stop", timeout=60)


def stop(proc: subprocess.Popen, sig: int = signal.SIGINT, timeout_s: float = 60,
         group: bool = True) -> int:
    """Send sig to the process group as Ctrl-C does (then SIGKILL what of the group is left after
    timeout_s), or with group=False to the process alone (the rest of its group is left
    alone: they may still be ending). The exit code (negative: killed by that signal)."""
    if proc.poll() is None:
        try:
            if group:
                os.killpg(proc.pid, sig)
            else:
                proc.send_signal(sig)
        except ProcessLookupError:
            pass
        try:
            proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            kill_group(proc.pid) if group else proc.kill()
            proc.wait()
    if group:
        kill_group(proc.pid)  # anything of its group that outlived it
    return proc.returncode


def kill_group(pgid: int) -> None:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def alive(pid: int) -> bool:
    """pid exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def descendants(pid: int) -> list[int]:
    """Every live process below pid (children, grandchildren, ...)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def wait_gone(pids: list[int], timeout_s: float = 60) -> list[int]:
    """Wait until none of pids is alive; those still alive after timeout_s."""
    deadline = time.monotonic() + timeout_s
    while (left := [p for p in pids if alive(p)]) and time.monotonic() < deadline:
        time.sleep(0.2)
    return left


class Processes:
    """`ros2 ...` processes of one test, each in its own session; all ended in close()."""

    def __init__(self, ros2: Ros2, tmp: Path):
        self.ros2, self.tmp = ros2, tmp
        self.procs: dict[str, subprocess.Popen] = {}
        self.pids: list[int] = []  # everything seen below them, ended at close()

    def start(self, name: str, *args: str, **kwargs) -> subprocess.Popen:
        proc = self.ros2.popen(*args, log=self.log_path(name), **kwargs)
        self.procs[name] = proc
        return proc

    def run(self, name: str, executable: str, *args: str, **kwargs) -> subprocess.Popen:
        """`ros2 run keepaway EXECUTABLE ARGS` in the background."""
        return self.start(name, "run", "keepaway", executable, *args, **kwargs)

    def log_path(self, name: str) -> Path:
        return self.tmp / f"{name}.log"

    def log(self, name: str) -> str:
        path = self.log_path(name)
        return path.read_text(errors="replace") if path.exists() else ""

    def logs(self) -> str:
        return "\n".join(f"--- {n}\n{self.log(n)[-3000:]}" for n in self.procs)

    def remember_tree(self) -> None:
        for proc in self.procs.values():
            self.pids += descendants(proc.pid)

    def stop(self, name: str, sig: int = signal.SIGINT, timeout_s: float = 60,
             group: bool = True) -> int:
        self.remember_tree()
        return stop(self.procs[name], sig, timeout_s, group)

    def close(self, timeout_s: float = 30) -> None:
        """Ctrl-C to every process group at once, wait, then SIGKILL what is left."""
        self.remember_tree()
        running = [p for p in self.procs.values() if p.poll() is None]
        for proc in running:
            try:
                os.killpg(proc.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + timeout_s
        for proc in self.procs.values():
            stop(proc, signal.SIGINT, max(0.1, deadline - time.monotonic()))
        for pid in wait_gone(self.pids, 10):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
