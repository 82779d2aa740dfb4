"""Fixtures of the conformance tests: the real ROS 2 tools run against keepaway.

- `ros2_tools_venv`: the venv holding ros2cli + launch (tests skip with the reason if absent).
- `ros2`: runs `ros2 ...` from it in the activated environment with this run's ROS_DOMAIN_ID
  (`ros2("node", "list")`, `ros2.until([...], ok)` to retry discovery); stops this domain's
  ros2 daemon at the end of the session.
- `ros2_procs`: background `ros2 run keepaway ...` / `ros2 launch ...` processes, each in its own
  process group, all ended (with everything they started) after the test.
- `lockstep_graph`, `realtime_graph`: a running simulator + 3 keeper nodes (keeper_0 learns with
  cmac, so it can swap; keeper_1 and keeper_2 play hand_coded), shared by the tests of a module;
  `graph.procs` is its Processes (logs: `graph.procs.log("keeper_0")`).
"""
from __future__ import annotations

import pytest

import ros2_tools

pytestmark = pytest.mark.ros


@pytest.fixture(scope="session")
def ros2_tools_venv():
    venv = ros2_tools.tools_venv()
    if venv is None:
        pytest.skip(ros2_tools.skip_reason())
    return venv


@pytest.fixture(scope="session")
def ros2(ros2_tools_venv):
    runner = ros2_tools.Ros2(ros2_tools_venv)
    yield runner
    runner.daemon_stop()


@pytest.fixture
def ros2_procs(ros2, tmp_path):
    procs = ros2_tools.Processes(ros2, tmp_path)
    yield procs
    procs.close()


class Graph:
    """A running keepaway graph started with the real `ros2 run`."""

    NODES = ["/keepaway_simulator", "/keeper_0", "/keeper_1", "/keeper_2"]

    def __init__(self, ros2, procs, mode: str):
        self.ros2, self.procs, self.mode = ros2, procs, mode
        for k in range(3):
            acts = ["--representation", "cmac"] if k == 0 else ["--policy", "hand_coded"]
            procs.run(f"keeper_{k}", "keeper", "--agent", f"keeper_{k}", *acts,
                      "--checkpoint-out", str(procs.tmp / f"keeper_{k}.npz"))
        procs.run("simulator", "simulator", "--mode", mode, "--hours", "1000", "--seed", "3")

    def wait_nodes(self, timeout_s: float = 180):
        """Every node of the graph is seen by `ros2 node list` (daemon)."""
        return self.ros2.until(["node", "list"],
                               lambda r: set(self.NODES) <= set(r.stdout.split()), timeout_s)


def _graph(ros2, tmp_path_factory, mode):
    procs = ros2_tools.Processes(ros2, tmp_path_factory.mktemp(f"{mode}_graph"))
    try:
        graph = Graph(ros2, procs, mode)
        graph.wait_nodes()
    except BaseException:
        print(procs.logs())
        procs.close()
        raise
    return graph


@pytest.fixture(scope="module")
def lockstep_graph(ros2, tmp_path_factory):
    graph = _graph(ros2, tmp_path_factory, "lockstep")
    yield graph
    graph.procs.close()


@pytest.fixture(scope="module")
def realtime_graph(ros2, tmp_path_factory):
    graph = _graph(ros2, tmp_path_factory, "realtime")
    yield graph
    graph.procs.close()
