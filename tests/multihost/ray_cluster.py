"""A Ray cluster over test hosts: `ray start --head` on one host, `ray start` workers on others.

Ray 2.61 requires token authentication for a cluster: one token file, generated here, is given to
every node and driver through RAY_AUTH_TOKEN_PATH, as docs/deployment.md tells a lab to do.
"""
from __future__ import annotations

import os
import secrets
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from netns import Host

PORT = 6379
RAY = str(Path(sys.executable).with_name("ray"))


def ray_env(tmp: Path) -> dict[str, str]:
    token = tmp / "auth_token"
    if not token.exists():
        token.write_text(secrets.token_hex(32))
        token.chmod(0o600)
    return dict(os.environ, RAY_AUTH_TOKEN_PATH=str(token), RAY_USAGE_STATS_ENABLED="0")


class RayCluster:
    """Head on `head`, one worker node per host in `workers`, each with `cpus` CPUs."""

    def __init__(self, tmp: Path, head: Host, workers: list[Host], cpus: int = 1):
        self.tmp = tmp
        self.env = ray_env(tmp)
        self.address = f"{head.address}:{PORT}"
        # Ray's socket paths must stay under 108 bytes: a short folder of its own
        self.ray_tmp = Path(tempfile.mkdtemp(prefix="kpwray", dir="/tmp"))
        common = ["--block", "--num-cpus", str(cpus), "--object-store-memory", "100000000",
                  "--temp-dir", str(self.ray_tmp), "--disable-usage-stats"]
        self.nodes: dict[str, subprocess.Popen] = {}
        self.logs: dict[str, Path] = {}
        try:
            self._start(head, ["--head", "--port", str(PORT), "--include-dashboard", "false",
                               "--node-ip-address", head.address, *common])
            for w in workers:
                self._start(w, ["--address", self.address, "--node-ip-address", w.address,
                                *common])
        except BaseException:
            self.close()
            raise

    def _start(self, host: Host, args: list[str], tries: int = 3) -> None:
        """Start a node; again if it gave up (Ray waits only 30 s for its raylet to register,
        which a loaded machine can exceed)."""
        log = self.tmp / f"ray_{host.name}.log"
        for attempt in range(tries):
            with log.open("wb") as f:
                proc = subprocess.Popen(host.command(["nice", "-n", "-5", RAY, "start", *args]),
                                        env=self.env,
                                        stdout=f, stderr=subprocess.STDOUT,
                                        start_new_session=True)
            self.nodes[host.name], self.logs[host.name] = proc, log
            deadline = time.monotonic() + 300
            while "Ray runtime started" not in log.read_text(errors="replace"):
                if proc.poll() is not None or time.monotonic() > deadline:
                    break
                time.sleep(0.2)
            else:
                return
            _killpg(proc, signal.SIGKILL)
            proc.wait()
            subprocess.run(["pkill", "-9", "-s", str(proc.pid)], capture_output=True)
        raise RuntimeError(f"ray node on {host.name} did not start in {tries} tries:\n"
                           f"{log.read_text(errors='replace')[-2000:]}")

    def kill(self, name: str) -> None:
        """SIGKILL a node with everything it started (a machine that died)."""
        proc = self.nodes[name]
        _killpg(proc, signal.SIGKILL)
        proc.wait()
        subprocess.run(["pkill", "-9", "-s", str(proc.pid)], capture_output=True)

    def close(self) -> None:
        for proc in reversed(list(self.nodes.values())):
            if proc.poll() is None:
                _killpg(proc, signal.SIGTERM)
        deadline = time.monotonic() + 5  # `ray start --block` often ignores SIGTERM: then SIGKILL
        for proc in reversed(list(self.nodes.values())):
            try:
                proc.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                _killpg(proc, signal.SIGKILL)
                proc.wait()
            # ray's daemons may have left the session of `ray start`: end what remains in it
            subprocess.run(["pkill", "-9", "-s", str(proc.pid)], capture_output=True)
        self.nodes.clear()
        shutil.rmtree(self.ray_tmp, ignore_errors=True)


def _killpg(proc: subprocess.Popen, sig: int) -> None:
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass


def trial_processes() -> dict[int, str]:
    """pid -> network namespace of every process now running a trial as a Ray task."""
    out = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        if cmd.startswith(b"ray::run_trial"):
            res = subprocess.run(["ip", "netns", "identify", pid], capture_output=True, text=True)
            out[int(pid)] = res.stdout.strip()
    return out
