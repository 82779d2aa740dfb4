"""`ros2 run` resolves keepaway's executables through the ament index; errors are clear."""
import os
import pathlib
import shutil
import subprocess
import sys
from importlib.metadata import distribution

import pytest

PREFIX = pathlib.Path(sys.prefix)
ROS2 = shutil.which("ros2", path=f"{PREFIX / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}")
SHIM = PREFIX / "bin" / "ros2"
EXECUTABLES = sorted(ep.name for ep in distribution("keepaway").entry_points
                     if ep.group == "console_scripts")


def ros2(*args, env=None):
    return subprocess.run([ROS2, *args], capture_output=True, text=True, timeout=120, env=env)


def test_package_is_in_the_ament_index():
    assert (PREFIX / "share/ament_index/resource_index/packages/keepaway").is_file()
    assert (PREFIX / "share/keepaway/package.xml").is_file()
    assert sorted(p.name for p in (PREFIX / "lib/keepaway").iterdir()) == EXECUTABLES


@pytest.mark.parametrize("executable", EXECUTABLES)
def test_every_executable_answers_help(executable):
    result = ros2("run", "keepaway", executable, "--help")
    assert result.returncode == 0, result.stderr
    assert "usage" in result.stdout.lower()


def test_unknown_package_fails_clearly():
    result = ros2("run", "no_such_package", "render")
    assert result.returncode != 0
    assert "no_such_package" in result.stderr and "not found" in result.stderr


def test_unknown_executable_fails_clearly():
    result = ros2("run", "keepaway", "no_such_executable")
    assert result.returncode != 0
    assert "no_such_executable" in result.stderr
    if SHIM.exists():
        assert all(name in result.stderr for name in EXECUTABLES)  # lists what exists


@pytest.mark.skipif(not SHIM.exists(), reason="a real ros2 is installed")
def test_minimal_ros2_only_runs():
    result = ros2("topic", "list")
    assert result.returncode == 2
    assert "only 'ros2 run'" in result.stderr and len(result.stderr.strip().splitlines()) == 1


@pytest.mark.skipif(not SHIM.exists(), reason="a real ros2 is installed")
def test_minimal_ros2_never_shadows_a_real_one(tmp_path):
    real = tmp_path / "ros2"
    real.write_text("#!/bin/sh\necho \"real ros2: $*\"\n")
    real.chmod(0o755)
    env = dict(os.environ, PATH=f"{PREFIX / 'bin'}{os.pathsep}{tmp_path}{os.pathsep}/usr/bin:/bin")
    result = subprocess.run([str(SHIM), "topic", "list"], capture_output=True, text=True, env=env,
                            timeout=60)
    assert result.returncode == 0
    assert result.stdout.strip() == "real ros2: topic list"


@pytest.mark.skipif(not SHIM.exists(), reason="a real ros2 is installed")
def test_ament_prefix_path_is_searched_first(tmp_path):
    index = tmp_path / "share/ament_index/resource_index/packages"
    index.mkdir(parents=True)
    (index / "keepaway").touch()
    exe = tmp_path / "lib/keepaway/render"
    exe.parent.mkdir(parents=True)
    exe.write_text("#!/bin/sh\necho \"overlay render $*\"\n")
    exe.chmod(0o755)
    env = dict(os.environ, AMENT_PREFIX_PATH=str(tmp_path))
    result = ros2("run", "keepaway", "render", "--x", env=env)
    assert result.returncode == 0 and result.stdout.strip() == "overlay render --x"
