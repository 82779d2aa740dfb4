"""Helpers of the replay tests: node processes that are always ended, a short recorded run.

Children inherit this session's ROS_DOMAIN_ID and localhost discovery (tests/conftest.py).
"""
from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

SIM = "keepaway_sim.ros.simulator_node"
KEEPER = "keeper_agents.ros.keeper_node"
RECORDER = "transfer_tools.ros.recorder_node"
REPLAY = "transfer_tools.ros.replay_node"
OFFLINE = "keeper_agents.ros.offline_keeper"
RENDER = "keepaway_sim.cli.render"


class Processes:
    """Starts `python -m MODULE` processes (logs under tmp); `close` ends every one of them."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.children: list[tuple[subprocess.Popen, Path, Path]] = []

    def start(self, module: str, *args: str) -> subprocess.Popen:
        i = len(self.children)
        name = module.rsplit(".", 1)[-1]
        out, err = self.tmp / f"{name}.{i}.out", self.tmp / f"{name}.{i}.err"
        with open(out, "wb") as o, open(err, "wb") as e:
            proc = subprocess.Popen([sys.executable, "-m", module, *args], stdout=o, stderr=e)
        self.children.append((proc, out, err))
        return proc

    def output(self, proc: subprocess.Popen) -> tuple[str, str]:
        """(stdout, stderr) written so far."""
        _, out, err = next(c for c in self.children if c[0] is proc)
        return out.read_text(errors="replace"), err.read_text(errors="replace")

    def wait(self, proc: subprocess.Popen, timeout_s: float) -> tuple[int, str, str]:
        """Wait for a process to end by itself: (returncode, stdout, stderr)."""
        rc = proc.wait(timeout_s)
        return (rc, *self.output(proc))

    def close(self) -> None:
        for proc, _, _ in reversed(self.children):
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + 20
        for proc, _, _ in reversed(self.children):
            try:
                proc.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def record_lockstep_run(procs: Processes, bag: Path, seed: int, episodes: int) -> None:
    """Three learning cmac keepers, the simulator (lockstep, markers every cycle) and a recorder
    (16 KiB chunks, so a cut copy of the bag has finished chunks to recover). Keepers and the
    simulator start only once the recorder reads their topics (as bringup --record does)."""
    recorder = procs.start(RECORDER, "--output", str(bag), "--chunk-size", "16384")
    keepers = [procs.start(KEEPER, "--agent", f"keeper_{k}", "--seed", str(seed),
                           "--no-save-on-exit", "--min-subscribers", "2") for k in range(3)]
    sim = procs.start(SIM, "--seed", str(seed), "--episodes", str(episodes), "--field-every",
                      "1", "--min-subscribers", "2", "--wait-keepers", "120")
    rc, out, err = procs.wait(sim, 300)
    assert rc == 0, err
    for proc in keepers:  # keepers stop first: nothing they publish is missed by the recorder
        proc.send_signal(signal.SIGINT)
        assert proc.wait(60) == 0
    recorder.send_signal(signal.SIGINT)
    rc, _, err = procs.wait(recorder, 60)
    assert rc == 0, err


def run(module: str, *args: str, timeout_s: float = 600) -> subprocess.CompletedProcess:
    """Run `python -m module args` to its end."""
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True,
                          text=True, timeout=timeout_s)


class ServiceCaller:
    """An rclpy node in the test process (own context) that calls services and waits."""

    def __init__(self, name: str):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.clients: dict[str, object] = {}

    def call(self, srv_type, service: str, request, timeout_s: float = 60):
        """The response of one call (waits for the service first)."""
        client = self.clients.get(service)
        if client is None:
            client = self.clients[service] = self.node.create_client(srv_type, service)
        assert client.wait_for_service(timeout_sec=timeout_s), f"no service {service}"
        future = client.call_async(request)
        self.rclpy.spin_until_future_complete(self.node, future, self.executor,
                                              timeout_sec=timeout_s)
        assert future.result() is not None, f"{service}: no response"
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.shutdown(context=self.context)
