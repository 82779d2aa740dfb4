"""Two OS processes exchange keepaway_msgs over ROS 2 in this run's own domain."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

PEER = pathlib.Path(__file__).with_name("peer.py")
pytestmark = pytest.mark.ros


def test_agent_state_crosses_processes():
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    topic = f"/keepaway/test_{os.getpid()}/state"
    listener = subprocess.Popen([sys.executable, str(PEER), "listener", topic, "5"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    talker = subprocess.Popen([sys.executable, str(PEER), "talker", topic],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        out, err = listener.communicate(timeout=60)
    finally:
        for proc in (talker, listener):
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
    assert listener.returncode == 0, err
    received = [json.loads(line) for line in out.splitlines()]
    assert len(received) == 5
    cycles = [m["cycle"] for m in received]
    assert cycles == sorted(cycles) and len(set(cycles)) == 5
    for m in received:
        assert m["agent"] == "keeper_2" and m["episode"] == 7
        assert m["state"] == [float(m["cycle"]), 13.5]
        assert m["reward"] == 3 * m["cycle"]
        assert m["must_decide"] == (m["cycle"] % 2 == 0)
        assert m["nanosec"] == (m["cycle"] * 100_000_000) % 1_000_000_000
