"""`source .venv/bin/activate` gives what a sourced ROS 2 install space gives; deactivate undoes it.

Checked in a fresh shell (no ROS variables, nothing of this test's Python), for the user's venv and,
when installed, for the real tools' venv, where ros2cli's `ros2 run/pkg/interface` must then work.
"""
import os
import pathlib
import subprocess
import sys

import pytest

import ros2_tools

PREFIX = pathlib.Path(sys.prefix)
SCRIPT = ros2_tools.ROOT / "scripts" / "ros_activate_hook.py"
VARS = ("AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH", "ROS_DISTRO", "ROS_VERSION",
        "ROS_PYTHON_VERSION")


def shell(venv: pathlib.Path, commands: str, **env) -> dict[str, str]:
    """Run bash commands after sourcing venv's activate; `show` prints the ROS variables."""
    script = (f'show() {{ for v in {" ".join(VARS)}; do echo "$1$v=${{!v-<unset>}}"; done; }}\n'
              f'source "{venv}/bin/activate"\n{commands}')
    out = subprocess.run(["bash", "-c", script], env={**ros2_tools.clean_environ(), **env},
                         capture_output=True, text=True, timeout=120, check=True).stdout
    return dict(line.split("=", 1) for line in out.splitlines() if "=" in line)


def test_activation_sets_the_ros_environment():
    got = shell(PREFIX, "show")
    assert got["AMENT_PREFIX_PATH"] == str(PREFIX)
    assert got["CMAKE_PREFIX_PATH"] == str(PREFIX)
    assert (got["ROS_DISTRO"], got["ROS_VERSION"], got["ROS_PYTHON_VERSION"]) == ("jazzy", "2", "3")


def test_activation_overlays_and_deactivate_restores():
    got = shell(PREFIX, "show in:; source \"$VIRTUAL_ENV/bin/activate\"; show again:; "
                "deactivate; show out:", AMENT_PREFIX_PATH="/opt/ros/jazzy",
                ROS_DISTRO="humble")
    assert got["in:AMENT_PREFIX_PATH"] == f"{PREFIX}:/opt/ros/jazzy"  # an overlay, as colcon's
    assert got["again:AMENT_PREFIX_PATH"] == f"{PREFIX}:/opt/ros/jazzy"  # twice: not doubled
    assert got["in:ROS_DISTRO"] == "jazzy"
    assert got["out:AMENT_PREFIX_PATH"] == "/opt/ros/jazzy"
    assert got["out:ROS_DISTRO"] == "humble"
    for var in ("CMAKE_PREFIX_PATH", "ROS_VERSION", "ROS_PYTHON_VERSION"):
        assert got[f"out:{var}"] == "<unset>", var


def test_ament_index_finds_keepaway_after_activation():
    got = shell(PREFIX, "echo share=$(python -c \"from ament_index_python.packages import "
                "get_package_share_directory as d; print(d('keepaway'))\")")
    assert got["share"] == str(PREFIX / "share" / "keepaway")


def test_hook_is_idempotent(tmp_path):
    venv = tmp_path / "v"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True,
                   timeout=120)
    run = [sys.executable, str(SCRIPT), "--venv", str(venv)]
    subprocess.run(run, check=True, capture_output=True, timeout=60)
    once = (venv / "bin/activate").read_text()
    subprocess.run(run, check=True, capture_output=True, timeout=60)
    assert (venv / "bin/activate").read_text() == once
    assert once.count(">>> keepaway ROS 2 environment") == 2  # in deactivate, and at the end


@pytest.mark.skipif(ros2_tools.tools_venv() is None, reason=ros2_tools.skip_reason())
def test_real_ros2cli_works_right_after_activation():
    venv = ros2_tools.tools_venv()
    env = {k: os.environ[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")}
    script = ("ros2 run keepaway simulator --help > /dev/null && echo run=ok; "
              "echo prefix=$(ros2 pkg prefix keepaway); "
              "ros2 interface show keepaway_msgs/srv/SaveCheckpoint > /dev/null && echo iface=ok")
    got = shell(venv, script, **env)
    assert got == {"run": "ok", "prefix": str(venv), "iface": "ok"}
