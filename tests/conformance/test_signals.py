"""Signals end a bringup run the way Ctrl-C does: nodes stopped, bag closed, checkpoints written.

The real `ros2 run` dies on SIGTERM without passing it on; bringup then ends with it (it asks for
SIGTERM when its `ros2` parent dies). The minimal `ros2 run` replaces itself with bringup, so the
signal reaches bringup directly: both must leave nothing running and nothing half-written.
"""
from __future__ import annotations

import json
import os
import re
import signal
import sys
import time
from pathlib import Path

import pytest

import ros2_tools
from keepaway_sim.ros.processes import command_line

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def started(procs, name, timeout_s=240) -> list[int]:
    """Wait for bringup's first progress line; the pids of its nodes."""
    deadline = time.monotonic() + timeout_s
    while not re.search(r"^episode ", procs.log(name), re.MULTILINE):
        assert procs.procs[name].poll() is None, procs.log(name)
        assert time.monotonic() < deadline, f"bringup made no progress\n{procs.log(name)}"
        time.sleep(0.5)
    first = next(line for line in procs.log(name).splitlines() if line.startswith("bringup:"))
    pids = [int(p) for p in re.findall(r"pid (\d+)", first)]
    assert len(pids) == 5, first  # simulator, 3 keepers, recorder
    return pids


def check_clean_end(procs, name, out: Path, node_pids: list[int], sig_name: str):
    log = procs.log(name)
    assert ros2_tools.wait_gone(node_pids, 60) == [], f"nodes left running\n{log}"
    summary = json.loads(log.strip().splitlines()[-1])
    assert summary["interrupted"] and summary["signal"] == sig_name, summary
    assert summary["died"] == [], summary
    assert summary["topics"]["/keepaway/keeper_0/state"][1] > 0  # bringup read the closed bag
    for k in range(3):
        assert (out / "checkpoints" / f"keeper_{k}.npz").is_file(), log


BRINGUP = ["--representation", "cmac", "--hours", "1000", "--record", "--json",
           "--progress-every", "1"]


def test_sigterm_to_real_ros2_run_ends_bringup_cleanly(ros2, ros2_procs, tmp_path):
    out = tmp_path / "run"
    proc = ros2_procs.run("bringup", "bringup", *BRINGUP, "--out", str(out))
    node_pids = started(ros2_procs, "bringup")
    bringup_pids = ros2_tools.descendants(proc.pid)
    ros2_procs.remember_tree()
    rc = ros2_procs.stop("bringup", signal.SIGTERM, group=False)  # `kill PID` of ros2 run only
    assert rc == -signal.SIGTERM  # ros2 run itself just dies...
    assert ros2_tools.wait_gone(bringup_pids, 120) == [], ros2_procs.log("bringup")  # ...bringup
    check_clean_end(ros2_procs, "bringup", out, node_pids, "SIGTERM")     # ends with it, cleanly


class MinimalProcs(ros2_tools.Processes):
    """`ros2 run` of the test's own venv (the user's set-up: the minimal ros2 unless a real one
    was installed there)."""

    def __init__(self, tmp):
        venv = Path(sys.prefix)
        super().__init__(ros2_tools.Ros2(venv, env=dict(os.environ)), tmp)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT],
                         ids=["SIGTERM", "SIGHUP", "SIGINT"])
def test_signal_to_bringup_ends_it_cleanly(sig, tmp_path):
    procs = MinimalProcs(tmp_path)
    try:
        out = tmp_path / "run"
        procs.run("bringup", "bringup", *BRINGUP, "--out", str(out))
        node_pids = started(procs, "bringup")
        pids = [procs.procs["bringup"].pid, *ros2_tools.descendants(procs.procs["bringup"].pid)]
        bringup_pid = next(p for p in pids if any(  # the launcher (ros2 run may be its parent)
            a.endswith("/lib/keepaway/bringup") for a in command_line(p)))
        os.kill(bringup_pid, sig)
        assert ros2_tools.wait_gone([bringup_pid], 120) == [], procs.log("bringup")
        check_clean_end(procs, "bringup", out, node_pids, signal.Signals(sig).name)
    finally:
        procs.close()
