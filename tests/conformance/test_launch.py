"""`ros2 launch keepaway keepaway.launch.py` starts bringup's graph and stops cleanly on Ctrl-C."""
from __future__ import annotations

import re
import signal
import time

import pytest

import ros2_tools
from keepaway_sim.ros import bringup
from keepaway_sim.ros.processes import command_line

pytestmark = [pytest.mark.ros, pytest.mark.slow]

LAUNCH = ("launch", "keepaway", "keepaway.launch.py")


def test_launch_file_is_installed_and_lists_its_arguments(ros2, ros2_tools_venv):
    assert (ros2_tools_venv / "share/keepaway/launch/keepaway.launch.py").is_file()
    result = ros2(*LAUNCH, "--show-args")
    assert result.returncode == 0, result.stderr
    for name in ("task", "representation", "policy", "mode", "episodes", "hours", "record",
                 "bag", "out", "params_file"):
        assert f"'{name}':" in result.stdout, name


def test_launch_refuses_a_run_without_an_end(ros2, tmp_path):
    result = ros2(*LAUNCH, f"out:={tmp_path / 'run'}", timeout=180)
    assert result.returncode != 0
    # bringup's error, with the options spelled as the launch's arguments
    assert "give episodes N or hours H" in result.stdout + result.stderr


def test_launch_refuses_to_replace_an_earlier_run(ros2, tmp_path):
    out = tmp_path / "run"
    ckpt = out / "checkpoints" / "keeper_0.npz"
    ckpt.parent.mkdir(parents=True)
    ckpt.write_bytes(b"an earlier run's learning")
    result = ros2(*LAUNCH, "episodes:=1", "record:=true", f"out:={out}", timeout=180)
    assert result.returncode != 0
    assert (f"out {out}: already holds results; pass force:=true"
            in result.stdout + result.stderr), result.stdout + result.stderr
    assert ckpt.read_bytes() == b"an earlier run's learning"
    assert [p.name for p in out.iterdir()] == ["checkpoints"]  # no bag, no logs: no node ran


def wait_for(condition, timeout_s: float, what: str, procs):
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}\n{procs.logs()}"
        time.sleep(0.5)


def test_launch_runs_the_graph_and_stops_on_ctrl_c(ros2, ros2_procs, tmp_path):
    out = tmp_path / "run"
    launch = ros2_procs.start("launch", *LAUNCH, "mode:=realtime", "hours:=1000", "task:=3v2",
                              "representation:=cmac", "record:=true", f"out:={out}", "seed:=5")
    nodes = ["/keepaway_simulator", "/keeper_0", "/keeper_1", "/keeper_2", "/keepaway_recorder"]
    listed = ros2.until(["node", "list"], lambda r: set(nodes) <= set(r.stdout.split()), 240)
    assert set(nodes) <= set(listed.stdout.split()), listed.stdout
    ros2.until(["topic", "echo", "--once", "/keepaway/episodes"],
               lambda r: r.returncode == 0 and "duration_cycles" in r.stdout, 240)
    ros2_procs.remember_tree()
    children = ros2_tools.descendants(launch.pid)
    assert len(children) >= 5, children  # the five nodes (and the Python re-exec, if any)
    rc = ros2_procs.stop("launch", signal.SIGINT, timeout_s=120)  # Ctrl-C: the process group
    log = ros2_procs.log("launch")
    assert rc == 0, log
    assert ros2_tools.wait_gone(children, 30) == [], log
    for k in range(3):  # keepers saved their learning on the way out
        assert (out / "checkpoints" / f"keeper_{k}.npz").is_file(), log
    bag = bringup.parse_args(["--hours", "1", "--record", "--out", str(out), "--force"]).record
    topics = bringup.bag_topics(bag)  # a finished bag: the strict reader opens it
    assert topics["/keepaway/keeper_0/state"][1] > 0, topics
    failed = [line for line in log.splitlines()
              if "process has died" in line and "exit code 0," not in line]
    assert not failed, lines_of_processes(log, failed)


def lines_of_processes(log: str, died: list[str]) -> str:
    """Every line launch printed for the processes of these 'process has died' lines, so a
    failure shows why they ended (a whole launch log is cut short in pytest's report)."""
    tags = {m.group(1) for line in died if (m := re.search(r"\[([\w.-]+)\]: process has died",
                                                             line))}
    return "\n".join(line for line in log.splitlines() if any(f"[{t}]" in line for t in tags))


def test_launch_ends_with_the_simulator(ros2, ros2_procs, tmp_path):
    result = ros2(*LAUNCH, "mode:=lockstep", "episodes:=3", "policy:=hand_coded",
                  f"out:={tmp_path / 'run'}", timeout=400)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "the simulator ended" in result.stdout + result.stderr
    assert "simulator: 3 episodes" in result.stdout + result.stderr


def test_nodes_end_when_launch_is_killed_by_sigterm(ros2, ros2_procs, tmp_path):
    """launch dies on SIGTERM leaving its children (its own log says so); keepaway's nodes end
    with their `ros2` parent all the same, also when it dies while they start (here: as soon as
    they are listed, before the keepers' warm-up is over)."""
    launch = ros2_procs.start("launch", *LAUNCH, "mode:=realtime", "hours:=1000",
                              "policy:=hand_coded", f"out:={tmp_path / 'run'}")
    nodes = ["/keepaway_simulator", "/keeper_0", "/keeper_1", "/keeper_2"]
    ros2.until(["node", "list"], lambda r: set(nodes) <= set(r.stdout.split()), 360)
    children = [p for p in ros2_tools.descendants(launch.pid)
                if any(a.endswith(("/lib/keepaway/simulator", "/lib/keepaway/keeper"))
                       for a in command_line(p))]
    assert len(children) == 4, children
    ros2_procs.remember_tree()
    ros2_procs.stop("launch", signal.SIGTERM, group=False)
    assert ros2_tools.wait_gone(children, 120) == [], ros2_procs.log("launch")
