"""Trials on a Ray cluster of two hosts (issue 15): the pool's results, and a dead worker loses
nothing that had finished."""
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from ray_cluster import RayCluster, trial_processes

pytest.importorskip("ray")
pytestmark = pytest.mark.slow

EXPERIMENT = [sys.executable, "-m", "transfer_tools.experiments.cli", "complexification",
              "--quick", "--trials", "2", "--quiet"]


def trial_files(out: Path) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes()
            for p in sorted((out / "trials").rglob("*.csv"))}


@pytest.fixture(scope="module")
def pool_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("pool") / "run"
    subprocess.run([*EXPERIMENT, "--out", str(out), "--workers", "2"], check=True,
                   capture_output=True, timeout=900)
    files = trial_files(out)
    assert len(files) == 6  # 3 arms x 2 trials
    return files


@pytest.fixture
def cluster(net, tmp_path):
    c = RayCluster(tmp_path, net.hosts[0], [net.hosts[1]])
    yield c
    c.close()


class Watcher(threading.Thread):
    """Records the network namespace of every Ray trial process seen while it runs."""

    def __init__(self, on_seen=None):
        super().__init__(daemon=True)
        self.seen: dict[int, str] = {}
        self.on_seen = on_seen
        self.stop = threading.Event()

    def run(self):
        while not self.stop.is_set():
            for pid, ns in trial_processes().items():
                if pid not in self.seen:
                    self.seen[pid] = ns
                    if self.on_seen:
                        self.on_seen(ns)
            time.sleep(0.05)


def _experiment(net, cluster, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(net.hosts[0].command([*EXPERIMENT, "--out", str(out), "--ray",
                                                cluster.address]),
                          env=cluster.env, capture_output=True, text=True, timeout=900)


def test_trials_on_two_hosts_equal_the_pool_run(net, cluster, pool_run, tmp_path):
    watcher = Watcher()
    watcher.start()
    try:
        res = _experiment(net, cluster, tmp_path / "ray")
    finally:
        watcher.stop.set()
        watcher.join()
    assert res.returncode == 0, res.stderr[-3000:]
    assert trial_files(tmp_path / "ray") == pool_run
    used = set(watcher.seen.values())
    assert {net.hosts[0].netns, net.hosts[1].netns} <= used, watcher.seen


def test_a_worker_killed_mid_trial_loses_nothing(net, cluster, pool_run, tmp_path):
    killed = threading.Event()

    def on_seen(ns):
        if ns == net.hosts[1].netns and not killed.is_set():
            killed.set()
            cluster.kill("h1")

    watcher = Watcher(on_seen)
    watcher.start()
    try:
        res = _experiment(net, cluster, tmp_path / "ray")
    finally:
        watcher.stop.set()
        watcher.join()
    assert killed.is_set(), "no trial ran on the worker host"
    assert res.returncode == 0, res.stderr[-3000:]  # the lost trial was retried on the head
    assert trial_files(tmp_path / "ray") == pool_run
