"""The bring-up runs every node as its own process, reports a keeper that died, restarts it (it
rejoins), records the run and stops everything at the end."""
import json
import re
import signal
import subprocess
import time

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_bringup_reports_and_restarts_a_killed_keeper(procs, tmp_path):
    proc = procs.start("bringup", "keepaway_sim.ros.bringup", "--policy", "hand_coded",
                       "--hours", "0.3", "--seed", "7", "--record", "--out", str(tmp_path / "run"),
                       "--progress-every", "1", "--json", pipe=True)
    first = proc.stdout.readline()
    pid = int(re.search(r"keeper_2 pid (\d+)", first).group(1))
    lines = []
    while not any(line.startswith("episode") for line in lines):  # live progress: running
        lines.append(proc.stdout.readline())
        assert lines[-1], "bringup ended before any progress"
    subprocess.run(["kill", "-9", str(pid)], check=True)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 1  # a process died during the run
    summary = json.loads(out.strip().splitlines()[-1])
    assert any(d.startswith(f"keeper_2 (pid {pid}) exited with -9") for d in summary["died"])
    assert summary["restarts"]["keeper_2"] == 1
    assert summary["total_cycles"] == int(0.3 * 36000)
    assert summary["received"]["keeper_2"] > 0
    topics = summary["topics"]
    for a in ("keeper_0", "keeper_1", "keeper_2"):
        assert topics[f"/keepaway/{a}/state"][1] == summary["total_cycles"] + summary["episodes"]
    for a in ("keeper_0", "keeper_1"):  # everything the simulator got is in the bag as well
        assert topics[f"/keepaway/{a}/decision"][1] == summary["received"][a]
        assert topics[f"/keepaway/{a}/experience"][1] > summary["received"][a]
    assert "restarted keeper_2" in out


def test_bringup_stops_everything_on_sigint(procs, tmp_path):
    proc = procs.start("bringup", "keepaway_sim.ros.bringup", "--policy", "always_hold",
                       "--hours", "100", "--out", str(tmp_path / "run"), "--json", pipe=True)
    first = proc.stdout.readline()
    pids = [int(p) for p in re.findall(r"pid (\d+)", first)]
    assert len(pids) == 4
    time.sleep(8)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130
    summary = json.loads(out.strip().splitlines()[-1])
    assert summary["interrupted"] and summary["died"] == []
    for pid in pids:  # every child is gone
        assert subprocess.run(["kill", "-0", str(pid)], capture_output=True).returncode != 0


def test_demo_prints_its_summary(procs, tmp_path):
    proc = procs.start("demo", "keepaway_sim.ros.demo", "--hours", "0.05", "--out",
                       str(tmp_path / "demo"), pipe=True)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0, out
    assert re.search(r"bringup: \d+ episodes, 1800 cycles", out)
    assert "hold time trend (s, by fifths of the run):" in out
    assert f"bag: {tmp_path / 'demo' / 'run.mcap'}" in out
    for topic in ("/keepaway/keeper_0/state", "/keepaway/keeper_2/experience", "/clock",
                  "/keepaway/episodes", "/keepaway/field"):
        assert re.search(rf"^  {re.escape(topic)} +\S+ +\d+$", out, re.MULTILINE), topic
