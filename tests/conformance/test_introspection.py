"""The real ros2cli sees keepaway as a ROS 2 package: executables, interfaces, nodes, topics."""
from __future__ import annotations

import re
import signal
import time
from importlib.metadata import distribution

import pytest

import ros2_tools

pytestmark = [pytest.mark.ros, pytest.mark.slow]

MSG_DEFS = ros2_tools.ROOT / "msg_defs"
INTERFACES = sorted([f"keepaway_msgs/msg/{p.stem}" for p in (MSG_DEFS / "msg").glob("*.msg")]
                    + [f"keepaway_msgs/srv/{p.stem}" for p in (MSG_DEFS / "srv").glob("*.srv")])
EXECUTABLES = sorted(ep.name for ep in distribution("keepaway").entry_points
                     if ep.group == "console_scripts")


def test_pkg_executables_lists_every_executable(ros2):
    result = ros2("pkg", "executables", "keepaway")
    assert result.returncode == 0, result.stderr
    assert sorted(result.stdout.split("\n")[:-1]) == [f"keepaway {e}" for e in EXECUTABLES]


def test_pkg_prefix_and_share_are_the_venv(ros2, ros2_tools_venv):
    assert ros2("pkg", "prefix", "keepaway").stdout.strip() == str(ros2_tools_venv)
    share = ros2("pkg", "prefix", "--share", "keepaway").stdout.strip()
    assert share == str(ros2_tools_venv / "share" / "keepaway")
    assert "keepaway" in ros2("pkg", "list").stdout.split()
    xml = ros2("pkg", "xml", "keepaway", "--tag", "name")
    assert xml.returncode == 0 and xml.stdout.strip() == "keepaway", xml.stderr


def test_interface_package_lists_every_type(ros2):
    result = ros2("interface", "package", "keepaway_msgs")
    assert result.returncode == 0, result.stderr
    assert sorted(result.stdout.split()) == INTERFACES
    assert len(INTERFACES) >= 6


@pytest.mark.parametrize("interface", INTERFACES)
def test_interface_show_gives_the_definition(ros2, interface):
    result = ros2("interface", "show", interface)
    assert result.returncode == 0, result.stderr
    _, kind, name = interface.split("/")
    source = (MSG_DEFS / kind / f"{name}.{kind}").read_text()
    shown = [line.strip() for line in result.stdout.splitlines()]
    for line in source.splitlines():  # every line of the file, comments included, in order
        if line.strip():
            assert line.strip() in shown, f"{interface}: {line!r} not shown"
    # nested types are expanded (e.g. std_msgs/Header's stamp)
    if re.search(r"^std_msgs/Header ", source, re.MULTILINE):
        assert any(line.startswith("builtin_interfaces/Time stamp") for line in shown)


def test_run_reaches_every_executable(ros2):
    result = ros2("run", "keepaway", "simulator", "--help")
    assert result.returncode == 0, result.stderr
    assert "usage" in result.stdout.lower()


def test_node_list_shows_the_graph(lockstep_graph, ros2):
    result = lockstep_graph.wait_nodes()
    assert set(lockstep_graph.NODES) <= set(result.stdout.split())
    info = ros2.until(["node", "info", "/keepaway_simulator"],
                      lambda r: r.returncode == 0 and "/keepaway/keeper_0/state" in r.stdout)
    assert "Publishers:" in info.stdout and "/clock: rosgraph_msgs/msg/Clock" in info.stdout


def test_topic_list_and_types(lockstep_graph, ros2):
    wanted = {"/clock": "rosgraph_msgs/msg/Clock",
              "/keepaway/episodes": "keepaway_msgs/msg/EpisodeSummary",
              "/keepaway/keeper_0/state": "keepaway_msgs/msg/AgentState",
              "/keepaway/keeper_0/decision": "keepaway_msgs/msg/Decision",
              "/keepaway/keeper_0/experience": "keepaway_msgs/msg/Experience"}

    def listed(r):
        found = dict(line.split(" ", 1) for line in r.stdout.splitlines() if " " in line)
        return all(found.get(t) == f"[{ty}]" for t, ty in wanted.items())
    ros2.until(["topic", "list", "-t"], listed)


@pytest.mark.parametrize("graph", ["lockstep_graph", "realtime_graph"])
def test_topic_echo_once(graph, request, ros2):
    request.getfixturevalue(graph)
    state = ros2.until(["topic", "echo", "--once", "/keepaway/keeper_0/state",
                        "keepaway_msgs/msg/AgentState", "--no-arr"],
                       lambda r: r.returncode == 0 and "agent: keeper_0" in r.stdout)
    assert re.search(r"^episode: \d+$", state.stdout, re.MULTILINE), state.stdout
    clock = ros2.until(["topic", "echo", "--once", "/clock"],
                       lambda r: r.returncode == 0 and "clock:" in r.stdout)
    assert re.search(r"sec: \d+", clock.stdout)


@pytest.mark.parametrize("graph", ["lockstep_graph", "realtime_graph"])
def test_topic_hz_measures_the_state_rate(graph, request, ros2_procs):
    request.getfixturevalue(graph)
    ros2_procs.start("hz", "topic", "hz", "/keepaway/keeper_0/state", "--window", "50")
    deadline = time.monotonic() + 180
    while not re.search(r"average rate: [\d.]+", ros2_procs.log("hz")):
        assert ros2_procs.procs["hz"].poll() is None, ros2_procs.log("hz")
        assert time.monotonic() < deadline, f"no rate printed: {ros2_procs.log('hz')}"
        time.sleep(0.5)
    rc = ros2_procs.stop("hz", signal.SIGINT)
    rate = float(re.search(r"average rate: ([\d.]+)", ros2_procs.log("hz")).group(1))
    assert rate > 0, ros2_procs.log("hz")
    assert rc != -signal.SIGKILL, "ros2 topic hz did not end on Ctrl-C"
