"""Every node's main(): --help prints usage without starting ROS; bad input is one clear line."""
import subprocess
import sys

import pytest

from keepaway_sim.ros import bringup, demo, simulator_node
from keeper_agents.ros import keeper_node
from transfer_tools.ros import recorder_node

MAINS = {"simulator": simulator_node.main, "keeper": keeper_node.main,
         "recorder": recorder_node.main, "bringup": bringup.main, "demo": demo.main}


@pytest.mark.parametrize("name", sorted(MAINS))
def test_help_exits_0_without_starting_ros(name, capsys):
    import rclpy
    with pytest.raises(SystemExit) as exc:
        MAINS[name](["--help"])
    assert exc.value.code == 0
    assert "usage:" in capsys.readouterr().out
    assert not rclpy.ok()


@pytest.mark.parametrize("module, args, message", [
    ("keepaway_sim.ros.simulator_node", ["--task", "3x2"], "task name must look like '3v2'"),
    ("keepaway_sim.ros.simulator_node", ["--episodes", "-1"], "episodes must be >= 0"),
    ("keeper_agents.ros.keeper_node", ["-r", "nope"], "unknown representation 'nope'; valid:"),
    ("keeper_agents.ros.keeper_node", ["--agent", "keeper_7"], "keeper_7 does not exist in 3v2"),
    ("keeper_agents.ros.keeper_node", ["--policy", "smart"], "unknown policy 'smart'"),
    ("keeper_agents.ros.keeper_node", ["--params", '{"bogus": 1}'], "unknown parameter(s)"),
    ("keepaway_sim.ros.bringup", ["--task", "3v2"], "give --episodes N or --hours H"),
])
def test_bad_arguments_fail_with_one_line(module, args, message):
    result = subprocess.run([sys.executable, "-m", module, *args], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 2
    last = result.stderr.strip().splitlines()[-1]
    assert message in last, result.stderr
