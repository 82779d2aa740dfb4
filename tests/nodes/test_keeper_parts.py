"""The keeper's runtime parts without ROS: patience with a dead simulator, periodic checkpoints
written off the decision path, swap checks that import no plugin on the decision thread."""
import subprocess
import sys

import numpy as np
import pytest

from keepaway_sim import TaskConfig
from keeper_agents.representations import load_representation, make_representation
from keeper_agents.ros.checkpointer import Checkpointer
from keeper_agents.ros.patience import Patience


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_patience_says_it_waits_then_gives_up():
    clock, said = Clock(), []
    p = Patience("the simulator", 30.0, said.append, quiet_s=2.0, every_s=10.0, clock=clock)
    assert not p.check() and said == []  # not yet noticeable
    clock.t += 2.5
    assert not p.check() and len(said) == 1
    assert "waiting for the simulator: nothing for 2 s; giving up after 30 s" in said[0]
    clock.t += 5
    assert not p.check() and len(said) == 1  # once, then every 10 s
    clock.t += 6
    assert not p.check() and len(said) == 2
    p.heard()  # a state: the wait starts over
    clock.t += 29
    assert not p.check()
    clock.t += 1
    assert p.check()
    assert p.give_up_message() == "no sign of the simulator for 30 s (timeout 30 s)"


def test_patience_zero_waits_forever_but_still_says_so():
    clock, said = Clock(), []
    p = Patience("the simulator", 0.0, said.append, clock=clock)
    clock.t += 1e6
    assert not p.check()
    assert "waiting forever" in said[-1]


@pytest.mark.parametrize("bad", [-1.0, float("nan"), float("inf")])
def test_patience_refuses_bad_timeouts(bad):
    with pytest.raises(ValueError, match="finite number >= 0"):
        Patience("x", bad, print)


def test_checkpointer_writes_the_snapshot_taken_at_submit(tmp_path):
    task = TaskConfig()
    rep = make_representation("cmac", task, None, 3)
    state = np.linspace(0, 1, task.n_state_vars)
    for _ in range(20):
        rep.learn(state, 0, 1.0, state, 1)
    expected = {k: v.copy() for k, v in rep.state_arrays().items()}
    warnings = []
    path = tmp_path / "k.npz"
    writer = Checkpointer(str(path), print, warnings.append)
    writer.submit(rep)
    for _ in range(20):  # learning goes on meanwhile: the snapshot must not change
        rep.learn(state, 1, 5.0, state, 0)
    assert writer.close(60)
    assert writer.written == 1 and not warnings
    saved = load_representation(path, task).state_arrays()
    assert set(saved) == set(expected)
    for k in expected:
        np.testing.assert_array_equal(saved[k], expected[k])
    assert not list(tmp_path.glob("*.tmp"))


def test_checkpointer_reports_a_failed_write_and_goes_on(tmp_path):
    (tmp_path / "file").write_text("not a folder")
    warnings = []
    writer = Checkpointer(str(tmp_path / "file" / "k.npz"), print, warnings.append)
    writer.submit(make_representation("cmac", TaskConfig(), None, 0))
    assert writer.close(60)
    assert writer.failed == 1 and "periodic checkpoint not written" in warnings[0]


def test_swap_checks_on_the_decision_thread_import_no_plugin():
    code = ("import sys\n"
            "from keeper_agents.ros import swap\n"
            "swap.check_name('nn')\n"
            "assert swap.normal_method('complexification') == 'complexify'\n"
            "try:\n"
            "    swap.check_name('nonsense')\n"
            "except ValueError as e:\n"
            "    assert 'valid:' in str(e) and 'nn' in str(e)\n"
            "else:\n"
            "    raise SystemExit('accepted nonsense')\n"
            "assert 'torch' not in sys.modules, 'torch imported'\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr


def test_bringup_finds_what_a_bag_lacks():
    from keepaway_sim.ros.bringup import bag_shortfall
    s = {"total_cycles": 100, "episodes": 4, "received": {"keeper_0": 30, "keeper_1": 20},
         "topics": {"/keepaway/keeper_0/state": ("AgentState", 104),
                    "/keepaway/keeper_1/state": ("AgentState", 104),
                    "/keepaway/keeper_0/decision": ("Decision", 30),
                    "/keepaway/episodes": ("EpisodeSummary", 4)}}
    assert bag_shortfall(s) == ["/keepaway/keeper_1/decision: 0 of 20 messages"]
    s["topics"]["/keepaway/keeper_1/decision"] = ("Decision", 21)
    assert bag_shortfall(s) == []
    s["topics"]["/keepaway/keeper_0/state"] = ("AgentState", 103)
    assert bag_shortfall(s) == ["/keepaway/keeper_0/state: 103 of 104 messages"]


def test_a_stuck_shutdown_is_ended_with_every_threads_traceback():
    # the main thread blocks in C holding the GIL (as a stuck rcl/DDS call may): the watchdog,
    # a C thread, still ends the process
    code = ("import ctypes, time\n"
            "from keeper_agents.ros.keeper_node import bound_shutdown\n"
            "bound_shutdown(1.0)\n"
            "ctypes.pythonapi.PyOS_snprintf  # loaded\n"
            "libc = ctypes.PyDLL(None)\n"  # PyDLL: the call keeps the GIL
            "libc.sleep(600)\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 1
    assert "Timeout" in result.stderr and "most recent call first" in result.stderr
