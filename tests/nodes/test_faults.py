"""Running nodes under faults: a keeper without its simulator says so and gives up; lockstep
waits for a live keeper however late and defaults only a dead one; an nn swap (rejected or
accepted) never stalls the decisions; bringup refuses bad options at once and shows a child's
fatal error; a keeper killed mid-run rejoins from its last periodic checkpoint."""
import json
import re
import signal
import subprocess
import sys
import time

import pytest
from keepaway_msgs.msg import Experience
from keepaway_msgs.srv import SwapRepresentation

from keepaway_sim import TaskConfig
from keepaway_sim.ros.topics import READER_QOS
from keeper_agents.representations import load_representation
from keeper_agents.ros.keeper_node import weights_digest

from node_procs import call

pytestmark = pytest.mark.ros


def wait_for(condition, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def test_keeper_says_it_waits_for_a_gone_simulator_and_gives_up(procs):
    others = [procs.keeper(k, "--policy", "hand_coded") for k in (1, 2)]
    sim = procs.sim("--seed", "2", "--episodes", "2")
    # keeper_0's 8 s also bound its joining: start it once the simulator is up and waiting for
    # it (a loaded machine can take longer than 8 s to start the simulator)
    wait_for(lambda: "waiting for" in procs.log(sim.proc), 300, "the simulator to wait")
    keeper = procs.keeper(0, "--policy", "hand_coded", "--simulator-timeout", "8")
    sim.result(300)
    assert keeper.wait(300) == 1  # gave up by itself, non-zero
    log = procs.log(keeper)
    assert "waiting for the simulator's states on /keepaway/keeper_0/state" in log
    assert "no sign of the simulator's states on /keepaway/keeper_0/state" in log
    assert "giving up after 8 s" in log
    assert all(p.poll() is None for p in others)  # the default timeout has not passed


def test_keeper_without_any_simulator_gives_up_joining(procs):
    keeper = procs.keeper(0, "--policy", "hand_coded", "--simulator-timeout", "5")
    assert keeper.wait(300) == 1
    log = procs.log(keeper)
    assert "waiting for the readers of its topics" in log and "not joining" in log


def test_live_keeper_is_waited_for_and_a_dead_one_defaulted(procs):
    keepers = procs.keepers("--policy", "hand_coded")
    sim = procs.sim("--seed", "5", "--hours", "10", "--decision-timeout", "0.3")
    sim.wait_until(lambda: len(sim.episodes) >= 3, 400, "3 episodes")
    keepers[1].send_signal(signal.SIGSTOP)  # alive, but not running: late by 1.5 s
    time.sleep(1.5)
    keepers[1].send_signal(signal.SIGCONT)
    mark = len(sim.episodes)
    sim.wait_until(lambda: len(sim.episodes) >= mark + 3, 400, "3 more episodes")
    assert set(sim.episodes[-1]["defaulted"].values()) == {0}
    keepers[1].kill()  # dead: defaulted once its liveliness lease has run out
    keepers[1].wait()
    sim.wait_until(lambda: sim.episodes[-1]["defaulted"]["keeper_1"] > 0, 400,
                   "the dead keeper_1 to be defaulted")
    end = sim.interrupt()
    assert end["defaulted"]["keeper_0"] == end["defaulted"]["keeper_2"] == 0
    log = procs.log(sim.proc)
    assert re.search(r"waiting for keeper_1: alive, decision \d+\.\d s late", log), log[-2000:]


def test_nn_swaps_rejected_or_accepted_never_stall_decisions(procs, ros_node):
    seen = []
    ros_node.create_subscription(Experience, "/keepaway/keeper_0/experience",
                                 lambda m: seen.append(m.representation), READER_QOS)
    procs.keepers("--representation", "cmac", "--seed", "6")
    swap = ros_node.create_client(SwapRepresentation, "/keepaway/keeper_0/swap_representation")
    assert swap.wait_for_service(timeout_sec=120)
    # a live keeper is waited for up to the silent timeout: a stall longer than 10 s defaults
    # (torch's import on the decision thread stalled it 6-8 s on an idle machine; off it, a
    # loaded 2-core machine still starves the decision thread of the GIL for a few seconds)
    sim = procs.sim("--seed", "6", "--hours", "5", "--decision-timeout", "5",
                    "--silent-timeout", "10")
    sim.wait_until(lambda: len(sim.episodes) >= 3, 400, "3 episodes")
    rejected = call(swap, SwapRepresentation.Request(representation="nn",
                                                     parameters='{"bogus": 1}'), 300)
    assert not rejected.success and "unknown parameter(s) ['bogus']" in rejected.message
    accepted = call(swap, SwapRepresentation.Request(representation="nn"), 600)
    assert accepted.success and "cmac -> nn" in accepted.message, accepted.message
    wait_for(lambda: seen[-1:] == ["nn"], 300, "keeper_0 to act with nn")
    mark = len(sim.episodes)
    sim.wait_until(lambda: len(sim.episodes) >= mark + 3, 400, "3 more episodes")
    end = sim.interrupt()
    assert set(end["defaulted"].values()) == {0}, end["defaulted"]


@pytest.mark.parametrize("args, message", [
    (["-r", "nonsense"], "keeper_0: unknown representation 'nonsense'; valid:"),
    (["--params", '{"bogus": 1}'], "keeper_0: unknown parameter(s) ['bogus']"),
    (["--params", "[1]"], "keeper_0: parameters must be a JSON object"),
    (["--policy", "smart"], "keeper_0: unknown policy 'smart'"),
    (["--decision-timeout", "nan"], "--decision-timeout must be a finite number > 0"),
    (["--decision-timeout", "0"], "--decision-timeout must be a finite number > 0"),
    (["--seed", "-1"], "--seed: must be in [0, 2**32), got -1"),
    (["--hours", "inf"], "--hours must be a finite number >= 0"),
    (["--task", "3x2"], "task name must look like '3v2'"),
    (["--silent-timeout", "-2"], "simulator: silent_timeout_s must be in 0.0..1000000.0"),
    (["--checkpoint-every", "-1"], "keeper_0: checkpoint_every must be >= 0"),
])
def test_bringup_refuses_bad_options_before_starting_anything(args, message, tmp_path):
    out = tmp_path / "run"
    result = subprocess.run([sys.executable, "-m", "keepaway_sim.ros.bringup", "--hours", "1",
                             "--out", str(out), *args], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 2, result.stderr
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("bringup: error: ") and message in last, result.stderr
    assert not out.exists()  # nothing was started


@pytest.mark.slow
def test_killed_keeper_rejoins_from_its_last_checkpoint(procs, tmp_path):
    out = tmp_path / "run"
    proc = procs.start("bringup", "keepaway_sim.ros.bringup", "--hours", "0.5", "--seed", "8",
                       "--checkpoint-every", "3", "--out", str(out), "--json", pipe=True)
    first = proc.stdout.readline()
    pid = int(re.search(r"keeper_2 pid (\d+)", first).group(1))
    ckpt = out / "checkpoints" / "keeper_2.npz"
    wait_for(ckpt.is_file, 600, "keeper_2's first periodic checkpoint")
    subprocess.run(["kill", "-9", str(pid)], check=True)
    saved = weights_digest(load_representation(ckpt, TaskConfig()))
    rejoined = f"keeper_2 acting with cmac from checkpoint {ckpt} (weights sha256 {saved})"
    log = out / "logs" / "keeper_2.log"
    # the restarted keeper says so once it plays: the rest of the half hour adds nothing
    wait_for(lambda: rejoined in log.read_text() or proc.poll() is not None, 900,
             "the restarted keeper_2 to play")
    proc.send_signal(signal.SIGINT)
    rest, _ = proc.communicate(timeout=300)
    summary = json.loads(rest.strip().splitlines()[-1])
    assert summary["restarts"]["keeper_2"] == 1
    assert rejoined in log.read_text()


def test_bringup_shows_a_keepers_fatal_error_and_stops_restarting_it(procs, tmp_path):
    out = tmp_path / "run"
    ckpt = out / "checkpoints" / "keeper_1.npz"
    proc = procs.start("bringup", "keepaway_sim.ros.bringup", "--checkpoint-every", "0",
                       "--hours", "0.2", "--out", str(out), pipe=True)
    first = proc.stdout.readline()
    pid = int(re.search(r"keeper_1 pid (\d+)", first).group(1))
    wait_for(lambda: "acting with" in (out / "logs" / "keeper_1.log").read_text(), 600,
             "keeper_1 to play")
    # what the restarted keeper_1 will load (an --out holding files is refused at start)
    ckpt.parent.mkdir(parents=True, exist_ok=True)
    ckpt.write_bytes(b"not a checkpoint")
    subprocess.run(["kill", "-9", str(pid)], check=True)
    # once bringup has given keeper_1 up, the rest of the run (two keepers, keeper_1's decisions
    # defaulted) shows nothing more about the restarts: stop it there
    given_up = "keeper_1 not restarted: it failed at start-up the same way twice"
    seen = first
    while given_up not in seen and (line := proc.stdout.readline()):
        seen += line
    proc.send_signal(signal.SIGINT)
    rest, _ = proc.communicate(timeout=300)
    text = seen + rest
    assert proc.returncode == 1  # a process died, whether or not the run was stopped
    assert "bringup: keeper_1 (pid" in text and "exited with -9" in text
    # the restarted keeper_1 cannot load its checkpoint: its error on bringup's console, once
    # per attempt, and no third attempt after it failed the same way twice
    assert len(re.findall(r"bringup: keeper_1: .*checkpoint.* \(log: ", text)) == 2, text
    assert "keeper_1 not restarted: it failed at start-up the same way twice" in text
    assert "restarted keeper_1 (pid" in text and "restart 3)" not in text
