"""`ros2 run` resolves keepaway's executables through the ament index; errors are clear.

Each test holds for the `ros2` of the user's venv (keepaway's minimal one, or a real ros2cli if one
was installed there) and, when scripts/test.sh installed them, for the real tools' venv; both run
in the environment `source VENV/bin/activate` gives.
"""
import json
import os
import pathlib
import subprocess
import sys
from importlib.metadata import distribution

import pytest

import ros2_tools

PREFIX = pathlib.Path(sys.prefix)
EXECUTABLES = sorted(ep.name for ep in distribution("keepaway").entry_points
                     if ep.group == "console_scripts")
_MARKER = "keepaway-minimal-ros2"
USER_ROS2_IS_MINIMAL = _MARKER in (PREFIX / "bin/ros2").read_text(errors="replace") \
    if (PREFIX / "bin/ros2").is_file() else False
_TOOLS = ros2_tools.tools_venv()


@pytest.fixture(scope="module", params=[
    pytest.param(PREFIX, id="user-venv"),
    pytest.param(_TOOLS, id="real-ros2cli",
                 marks=pytest.mark.skipif(_TOOLS is None, reason=ros2_tools.skip_reason())),
])
def any_ros2(request):
    """`ros2` of the user's venv, then of the real tools' venv."""
    return ros2_tools.Ros2(request.param)


def test_package_is_in_the_ament_index():
    assert (PREFIX / "share/ament_index/resource_index/packages/keepaway").is_file()
    assert (PREFIX / "share/keepaway/package.xml").is_file()
    assert (PREFIX / "share/keepaway/launch/keepaway.launch.py").is_file()
    assert sorted(p.name for p in (PREFIX / "lib/keepaway").iterdir()) == EXECUTABLES


def test_launchers_are_import_safe():
    """A spawned multiprocessing worker imports the main script again: that must not run it."""
    for exe in EXECUTABLES:
        text = (PREFIX / "lib/keepaway" / exe).read_text()
        assert 'if __name__ == "__main__":' in text, exe
    result = subprocess.run([sys.executable, "-c", "import runpy, sys; runpy.run_path("
                             f"{str(PREFIX / 'lib/keepaway/bringup')!r}, run_name='__mp_main__')"
                             "; print('imported')"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0 and result.stdout.strip() == "imported", result.stderr


@pytest.mark.parametrize("executable", EXECUTABLES)
def test_every_executable_answers_help(any_ros2, executable):
    result = any_ros2("run", "keepaway", executable, "--help")
    assert result.returncode == 0, result.stderr
    assert "usage" in result.stdout.lower()


def test_unknown_package_fails_clearly(any_ros2):
    result = any_ros2("run", "no_such_package", "render")
    assert result.returncode != 0
    assert "no_such_package" in result.stderr and "not found" in result.stderr.lower()


def test_unknown_executable_fails_clearly(any_ros2):
    result = any_ros2("run", "keepaway", "no_such_executable")
    assert result.returncode != 0
    if ros2_tools.is_real_ros2(pathlib.Path(any_ros2.exe)):
        assert "No executable found" in result.stderr
    else:  # the minimal one names it and lists what exists
        assert "no_such_executable" in result.stderr
        assert all(name in result.stderr for name in EXECUTABLES)


def test_ament_prefix_path_is_searched_first(any_ros2, tmp_path):
    index = tmp_path / "share/ament_index/resource_index/packages"
    index.mkdir(parents=True)
    (index / "keepaway").touch()
    exe = tmp_path / "lib/keepaway/render"
    exe.parent.mkdir(parents=True)
    exe.write_text("#!/bin/sh\necho \"overlay render $*\"\n")
    exe.chmod(0o755)
    overlay = f"{tmp_path}{os.pathsep}{any_ros2.env['AMENT_PREFIX_PATH']}"
    result = any_ros2("run", "keepaway", "render", "--x", env={"AMENT_PREFIX_PATH": overlay})
    assert result.returncode == 0 and result.stdout.strip() == "overlay render --x", result.stderr


@pytest.mark.slow
def test_experiment_with_its_default_process_pool(any_ros2, tmp_path):
    """The default --workers (all cores) starts spawned workers, which import the launcher."""
    if _TOOLS is not None and not ros2_tools.is_real_ros2(pathlib.Path(any_ros2.exe)):
        pytest.skip("both ros2s start the same launcher: checked once, with the real ros2cli")
    out = tmp_path / "exp"
    result = any_ros2("run", "keepaway", "experiment", "complexification", "--quick",
                      "--limit", "2", "--quiet", "--out", str(out), timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    line = json.loads(result.stdout.strip().splitlines()[-1])
    assert line["ran"] == 2 and line["remaining"] > 0, line


@pytest.mark.skipif(not USER_ROS2_IS_MINIMAL, reason="the venv's ros2 is not keepaway's minimal one")
def test_minimal_ros2_only_runs():
    result = ros2_tools.Ros2(PREFIX)("topic", "list")
    assert result.returncode == 2
    assert "only 'ros2 run'" in result.stderr and len(result.stderr.strip().splitlines()) == 1


@pytest.mark.skipif(not USER_ROS2_IS_MINIMAL, reason="the venv's ros2 is not keepaway's minimal one")
def test_minimal_ros2_never_shadows_a_real_one(tmp_path):
    real = tmp_path / "ros2"
    real.write_text("#!/bin/sh\necho \"real ros2: $*\"\n")
    real.chmod(0o755)
    env = dict(os.environ, PATH=f"{PREFIX / 'bin'}{os.pathsep}{tmp_path}{os.pathsep}/usr/bin:/bin")
    result = subprocess.run([str(PREFIX / "bin/ros2"), "topic", "list"], capture_output=True,
                            text=True, env=env, timeout=60)
    assert result.returncode == 0
    assert result.stdout.strip() == "real ros2: topic list"
