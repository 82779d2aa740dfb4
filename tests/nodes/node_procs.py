"""Helpers of the node tests: node processes that are always ended, the simulator's JSON lines.

Children inherit this session's ROS_DOMAIN_ID and localhost discovery (tests/conftest.py).
"""
from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from keepaway_sim.ros.bringup import SimEvents

SIM = "keepaway_sim.ros.simulator_node"
KEEPER = "keeper_agents.ros.keeper_node"
RECORDER = "transfer_tools.ros.recorder_node"


class Sim(SimEvents):
    """A running simulator with --json: its JSON lines are collected by bringup's reader."""

    def __init__(self, proc: subprocess.Popen):
        self.proc = proc
        super().__init__(proc.stdout)

    def wait_until(self, condition, timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition():
            assert self.proc.poll() is None or condition(), f"simulator ended before {what}"
            assert time.monotonic() < deadline, f"timed out waiting for {what}"
            time.sleep(0.05)

    def result(self, timeout_s: float) -> dict:
        """Wait for the run to end by itself; its summary."""
        rc = self.proc.wait(timeout_s)
        self.join(10)
        assert rc == 0 and self.end is not None, f"simulator exited with {rc}"
        return self.end

    def interrupt(self, timeout_s: float = 30) -> dict:
        self.proc.send_signal(signal.SIGINT)
        return self.result(timeout_s)


class Processes:
    """Starts node processes (logs under tmp) and ends every one of them in teardown."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.children: list[subprocess.Popen] = []

    def start(self, name: str, module: str, *args: str, pipe: bool = False) -> subprocess.Popen:
        log = open(self.tmp / f"{name}.{len(self.children)}.log", "wb")
        proc = subprocess.Popen([sys.executable, "-m", module, *args],
                                stdout=subprocess.PIPE if pipe else log, stderr=log,
                                text=pipe or None)
        log.close()
        self.children.append(proc)
        return proc

    def keeper(self, k: int, *args: str) -> subprocess.Popen:
        return self.start(f"keeper_{k}", KEEPER, "--agent", f"keeper_{k}",
                          "--checkpoint-out", str(self.tmp / f"keeper_{k}.npz"), *args)

    def keepers(self, *args: str, n: int = 3) -> list[subprocess.Popen]:
        return [self.keeper(k, *args) for k in range(n)]

    def sim(self, *args: str) -> Sim:
        return Sim(self.start("simulator", SIM, "--json", *args, pipe=True))

    def log(self, proc: subprocess.Popen) -> str:
        i = self.children.index(proc)
        return "\n".join(p.read_text(errors="replace") for p in self.tmp.glob(f"*.{i}.log"))

    def close(self) -> None:
        for proc in reversed(self.children):
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + 20
        for proc in reversed(self.children):
            try:
                proc.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            if proc.stdout is not None:
                proc.stdout.close()



@contextlib.contextmanager
def spun_node(prefix: str):
    """An rclpy node in this process (own context), spun by a background executor thread."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"{prefix}_{os.getpid()}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        yield node
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        thread.join(5)

def call(client, request, timeout_s: float = 60.0):
    """Call a service from the test's node (its executor spins elsewhere) and wait for the answer."""
    assert client.wait_for_service(timeout_sec=60)
    future = client.call_async(request)
    deadline = time.monotonic() + timeout_s
    while not future.done():
        assert time.monotonic() < deadline, "no response"
        time.sleep(0.02)
    return future.result()


def reference_durations(seed: int, episodes: int, policy: str = "hand_coded") -> list[int]:
    """Episode durations of the in-process simulator with a benchmark policy per keeper."""
    from keepaway_sim import KeepawayGame, TaskConfig, make_policy
    task = TaskConfig()
    game = KeepawayGame(task, seed=seed)
    pol = make_policy(policy, task, 0)
    out = []
    while len(out) < episodes:
        res = game.step({k: pol(game.state(k)) for k in game.deciding_keepers()})
        if res.done:
            out.append(res.cycle)
            game.reset()
    return out
