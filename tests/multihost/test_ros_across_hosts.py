"""ROS 2 across hosts (issue 15): simulator, each keeper and the recorder on hosts of their own.

Lockstep over the network gives the one-host run's bag message for message; discovery works
with multicast, with static peers and with a discovery server on a network without multicast;
realtime keeps its lateness figures.
"""
import subprocess

import pytest

from graph import Placement, bag_messages, run_graph
from hosts import KEEPER, SIM, HostProcesses, discovery_server_command, ros_env
from netns import LOCAL
from node_procs import reference_durations

pytestmark = [pytest.mark.ros, pytest.mark.slow]

LEARNING = ["--representation", "cmac", "--seed", "5"]


@pytest.fixture
def spread(net):
    h = net.hosts
    return Placement(h[0], (h[1], h[2], h[3]), h[4])


def test_lockstep_across_hosts_records_the_one_host_bag(net, spread, tmp_path):
    sim_args = ["--seed", "21", "--episodes", "8", "--decision-timeout", "30"]
    runs = {}
    for name, where, env in (
            ("one_host", Placement(LOCAL, (LOCAL,) * 3, LOCAL), None),
            ("across", spread, ros_env(net, "multicast"))):
        logs = tmp_path / name
        logs.mkdir()
        procs = HostProcesses(logs, env or dict(__import__("os").environ))
        try:
            end = run_graph(procs, where, sim_args, LEARNING, bag=logs / "run")
        finally:
            procs.close()
        assert set(end["defaulted"].values()) == {0}, end["defaulted"]
        runs[name] = (end, bag_messages(logs / "run"))
    (end_a, bag_a), (end_b, bag_b) = runs["one_host"], runs["across"]
    assert end_a["durations"] == end_b["durations"] and len(end_a["durations"]) == 8
    assert sorted(bag_a) == sorted(bag_b)
    assert any(t.endswith("/experience") for t in bag_a)
    for topic in bag_a:
        assert len(bag_a[topic]) == len(bag_b[topic]), topic
        assert bag_a[topic] == bag_b[topic], f"{topic}: messages differ"


@pytest.mark.parametrize("mode", ["static_peers", "discovery_server"])
def test_discovery_without_multicast(net, spread, tmp_path, mode):
    net.set_multicast(False)
    procs = HostProcesses(tmp_path, ros_env(net, mode))
    try:
        if mode == "discovery_server":
            procs.start(net.hosts[0], "discovery", discovery_server_command(net.hosts[0]))
        end = run_graph(procs, spread, ["--seed", "11", "--episodes", "4",
                                        "--decision-timeout", "30"], ["--policy", "hand_coded"])
    finally:
        procs.close()
        net.set_multicast(True)
    assert set(end["defaulted"].values()) == {0}, end["defaulted"]
    assert end["durations"] == reference_durations(11, 4)


def test_realtime_across_hosts_keeps_its_cycle(net, spread, tmp_path):
    procs = HostProcesses(tmp_path, ros_env(net, "multicast"))
    try:
        end = run_graph(procs, spread, ["--seed", "12", "--episodes", "2", "--mode", "realtime"],
                        ["--policy", "hand_coded"])
    finally:
        procs.close()
    lateness = end["lateness_ms"]
    assert lateness["cycles"] == end["total_cycles"] == sum(end["durations"]) > 0
    assert 0 <= lateness["p50"] <= lateness["p99"] <= lateness["max"]
    assert sum(end["received"].values()) > 0  # decisions crossed the network within the cycle


def test_multicast_off_really_blocks_default_discovery(net, spread, tmp_path):
    """The no-multicast network of the tests above is real: default discovery finds nobody, and
    the simulator, missing its keepers, refuses to start."""
    net.set_multicast(False)
    procs = HostProcesses(tmp_path, ros_env(net, "multicast"))
    try:
        for k, host in enumerate(spread.keepers):
            procs.node(host, f"keeper_{k}", KEEPER, "--agent", f"keeper_{k}", "--policy",
                       "hand_coded")
        sim = procs.node(spread.sim, "simulator", SIM, "--episodes", "1", "--wait-keepers", "20")
        rc = sim.wait(600)
        log = procs.log(sim)
    finally:
        procs.close()
        net.set_multicast(True)
    assert rc != 0 and "not started" in log and "keeper_0" in log, log[-2000:]
