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


@pytest.mark.parametrize("prog, module, args, message", [
    ("simulator", "keepaway_sim.ros.simulator_node", ["-p", "cycle_ms:=0.0"],
     "cycle_ms must be in 1.0..60000.0"),
    ("keeper", "keeper_agents.ros.keeper_node", ["-p", "agent:=keeper_7"],
     "keeper_7 does not exist in 3v2"),
    ("offline_keeper", "keeper_agents.ros.offline_keeper", ["-p", "last:=-5"],
     "last must be in 0..1000000000000"),
    ("recorder", "transfer_tools.ros.recorder_node", ["-p", "compression:=lz4"],
     "parameter compression: must be one of zstd, none, got 'lz4'"),
    ("replay", "transfer_tools.ros.replay_node", ["-p", "rate:=0.0"],
     "rate must be in 1e-06..1000000.0"),
])
def test_a_bad_ros_parameter_fails_with_one_line_and_status_2(prog, module, args, message):
    result = subprocess.run([sys.executable, "-m", module, "--ros-args", *args],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    errors = [line for line in result.stderr.splitlines() if "error" in line.lower()]
    assert len(errors) == 1 and errors[0].startswith(f"{prog}: error: {message}"), result.stderr


def test_a_keeper_that_would_replace_a_checkpoint_fails_with_one_line(tmp_path):
    existing = tmp_path / "keeper_0.npz"
    existing.write_bytes(b"an earlier result")
    result = subprocess.run([sys.executable, "-m", "keeper_agents.ros.keeper_node",
                             "--checkpoint-out", str(existing)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().splitlines() == [
        f"keeper: error: checkpoint_out {existing}: already exists (an earlier result); pass "
        f"--force to replace it, or --checkpoint {existing} to continue from it"]
    assert existing.read_bytes() == b"an earlier result"
