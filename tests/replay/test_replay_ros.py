"""Replay over ROS: a recorded lockstep run played back, recorded again, paced, paused, learned
from by the offline keeper, and rendered.

Compared between the recorded and the re-recorded bag: every message's topic, type and CDR
payload bytes, in bag order. Not compared: log and publish times (the recorder stamps them with
its wall clock at reception, so they are replay times) and the channel QoS metadata (the
replay offers the recorded reliability/durability with a deeper history). /clock needs no care:
its payload is the recorded simulated time, republished byte for byte.
"""
from __future__ import annotations

import re
import signal
import time

import numpy as np
import pytest

from replay_procs import (
    OFFLINE, RECORDER, RENDER, REPLAY, Processes, ServiceCaller, record_lockstep_run, run,
)
from transfer_tools.bag import BagReader, recover
from transfer_tools.cli.transfer import main as transfer_main
from transfer_tools.replay.schedule import ReplayOptions, plan_replay, schedule

pytestmark = pytest.mark.ros

DONE = re.compile(r"replay: done: (\d+) messages, simulated time ([\d.]+) s.* in ([\d.]+) s wall")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A short lockstep run of three learning cmac keepers, recorded; every process ended."""
    tmp = tmp_path_factory.mktemp("recorded")
    procs = Processes(tmp)
    bag = tmp / "run.mcap"
    try:
        record_lockstep_run(procs, bag, seed=3, episodes=8)
    finally:
        procs.close()
    return bag


@pytest.fixture
def procs(tmp_path):
    p = Processes(tmp_path)
    yield p
    p.close()


@pytest.fixture
def caller():
    c = ServiceCaller("replay_test_caller")
    yield c
    c.close()


def messages(bag) -> list[tuple[str, str, bytes]]:
    return [(m.topic, m.type_name, m.data) for m in BagReader(bag).messages(decode=False)]


def replay_recorded(procs, bag, out, *args) -> str:
    """Replay `bag` to a fresh recorder writing `out`; the replay's stdout."""
    recorder = procs.start(RECORDER, "--output", str(out))
    replay = procs.start(REPLAY, str(bag), "--wait-subscribers", "1", *args)
    rc, stdout, stderr = procs.wait(replay, 120)
    assert rc == 0, stderr
    recorder.send_signal(signal.SIGINT)
    assert procs.wait(recorder, 60)[0] == 0
    return stdout


def test_fast_replay_recorded_again_holds_the_same_messages(recorded, procs, tmp_path):
    original = messages(recorded)
    assert {t for t, _, _ in original} >= {"/clock", "/keepaway/field", "/keepaway/episodes",
                                           "/keepaway/keeper_0/experience"}
    stdout = replay_recorded(procs, recorded, tmp_path / "again.mcap", "--fast")
    assert int(DONE.search(stdout).group(1)) == len(original)
    again = messages(tmp_path / "again.mcap")
    assert len(again) == len(original)
    first_diff = next((i for i, (a, b) in enumerate(zip(original, again)) if a != b), None)
    assert first_diff is None, f"message {first_diff}: {original[first_diff][:2]} recorded, " \
                               f"{again[first_diff][:2]} replayed"


def test_episode_range_replays_exactly_the_schedule(recorded, procs, tmp_path):
    options = ReplayOptions(first_episode=2, last_episode=3)
    want = [(i.topic, i.type_name, i.data)
            for i in schedule(plan_replay(BagReader(recorded), options))]
    episodes = {m.message.episode for m in BagReader(recorded).messages("/keepaway/episodes")}
    assert 0 < len(want) < len(messages(recorded)) and {2, 3} < episodes
    replay_recorded(procs, recorded, tmp_path / "episodes.mcap", "--fast", "--episodes", "2:3")
    got = messages(tmp_path / "episodes.mcap")
    assert got == want
    summaries = [m.message.episode for m in BagReader(tmp_path / "episodes.mcap").messages(
        "/keepaway/episodes")]
    assert summaries == [2, 3]


def test_rate_2_takes_about_half_the_simulated_time(recorded, procs):
    options = ReplayOptions(end_s=8.0)
    items = list(schedule(plan_replay(BagReader(recorded), options)))
    simulated = (items[-1].sim_ns - items[0].sim_ns) / 1e9
    replay = procs.start(REPLAY, str(recorded), "--rate", "2", "--end", "8")
    rc, stdout, stderr = procs.wait(replay, 120)
    assert rc == 0, stderr
    count, _, wall = DONE.search(stdout).groups()
    assert int(count) == len(items)
    assert 0.5 * simulated / 2 <= float(wall) <= 2.0 * simulated / 2 + 1.0, (simulated, wall)


def test_offline_keeper_fed_by_replay_equals_the_transfer_cli(recorded, procs, caller,
                                                              tmp_path):
    from std_srvs.srv import Trigger
    common = ["--method", "value_to_value", "--target", "rbf", "--target-params",
              '{"n_tilings": 8}', "--params", '{"passes": 3}', "--seed", "7"]
    keeper = procs.start(OFFLINE, "--agent", "keeper_1", *common, "--out",
                         str(tmp_path / "offline.npz"))
    early = caller.call(Trigger, "/keepaway/keeper_1/train_offline", Trigger.Request())
    assert (early.success, early.message) == (False, "rejected: no experience received yet")
    assert keeper.poll() is None  # rejected, still running
    replay = procs.start(REPLAY, str(recorded), "--fast", "--topics",
                         "/keepaway/keeper_1/experience", "--wait-subscribers", "1")
    rc, *outputs = procs.wait(replay, 120)
    assert rc == 0, outputs
    rc, stdout, stderr = procs.wait(keeper, 120)
    assert rc == 0, stderr
    assert "(end marker)" in stdout and "wrote checkpoint" in stdout
    assert transfer_main(["--bag", str(recorded), "--agent", "keeper_1", *common, "--quiet",
                          "--out", str(tmp_path / "cli.npz")]) == 0
    a, b = np.load(tmp_path / "offline.npz"), np.load(tmp_path / "cli.npz")
    assert sorted(a.files) == sorted(b.files)
    for key in a.files:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    from keeper_agents.representations import load_representation
    ra, rb = load_representation(tmp_path / "offline.npz"), load_representation(
        tmp_path / "cli.npz")
    probes = np.random.default_rng(0).uniform(0, 15, (20, 13))
    assert np.abs(ra.q_values(probes[0])).max() > 0  # it learned something
    for s in probes:
        assert np.array_equal(ra.q_values(s), rb.q_values(s))


def test_pause_service_holds_the_replay(recorded, procs, caller):
    from std_srvs.srv import SetBool
    # 20 s of simulated time at the recorded pace: still running when the calls come
    replay = procs.start(REPLAY, str(recorded), "--end", "20", "--progress-every", "0")

    def call(data: bool) -> str:
        response = caller.call(SetBool, "/keepaway_replay/pause", SetBool.Request(data=data))
        assert response.success
        return response.message

    first = call(True)
    paused_at = re.match(r"paused at simulated time ([\d.]+) s$", first).group(1)
    time.sleep(1.0)
    assert replay.poll() is None
    # nothing was published while paused: the replay is still at the same simulated time
    assert call(True) == f"paused at simulated time {paused_at} s (already paused)"
    assert call(False) == f"playing at simulated time {paused_at} s"
    replay.send_signal(signal.SIGINT)
    rc, stdout, stderr = procs.wait(replay, 60)
    assert rc == 130, stderr
    assert "replay: interrupted: " in stdout


def test_loop_replays_until_interrupted(recorded, procs):
    count = BagReader(recorded).topics["/keepaway/episodes"].message_count
    replay = procs.start(REPLAY, str(recorded), "--fast", "--loop", "--topics",
                         "/keepaway/episodes", "--progress-every", "0.1")
    deadline = time.monotonic() + 60
    while max(map(int, re.findall(r"^replay: (\d+) messages", procs.output(replay)[0], re.M)),
              default=0) <= 2 * count:  # past the second pass
        assert replay.poll() is None and time.monotonic() < deadline, procs.output(replay)
        time.sleep(0.1)
    replay.send_signal(signal.SIGINT)
    rc, stdout, _ = procs.wait(replay, 30)
    assert rc == 130
    passes = re.search(r"replay: interrupted: .*; (\d+) complete pass\(es\)", stdout).group(1)
    assert int(passes) >= 2


def test_truncated_bag_replays_after_recovery(recorded, procs, tmp_path):
    data = recorded.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:len(data) // 2])
    result = run(REPLAY, str(cut), "--fast")
    assert result.returncode == 1 and result.stderr.count("\n") == 1
    assert "truncated or unfinished MCAP file" in result.stderr
    report = recover(cut, tmp_path / "recovered.mcap")
    assert 0 < report.messages < BagReader(recorded).message_count
    replay = procs.start(REPLAY, str(report.output), "--fast")
    rc, stdout, stderr = procs.wait(replay, 120)
    assert rc == 0, stderr
    assert int(DONE.search(stdout).group(1)) == report.messages


def test_damage_found_while_playing_is_one_line_and_exit_1(recorded, tmp_path):
    from mcap.reader import make_reader
    with open(recorded, "rb") as f:
        chunks = sorted((c.chunk_start_offset, c.chunk_length)
                        for c in make_reader(f).get_summary().chunk_indexes)
    assert len(chunks) >= 2
    off, length = chunks[-1]  # the last chunk's data: the summary (read at open) is intact
    data = bytearray(recorded.read_bytes())
    data[off + length // 2] ^= 0x10
    bad = tmp_path / "bitflip.mcap"
    bad.write_bytes(bytes(data))
    result = run(REPLAY, str(bad), "--fast")
    assert result.returncode == 1, result.stderr
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("replay: error: ")
    assert "Traceback" not in result.stderr
    assert " messages on " in result.stdout  # it opened the bag and started playing


def test_render_a_recorded_episode(recorded, tmp_path):
    summaries = [m.message for m in BagReader(recorded).messages("/keepaway/episodes")]
    result = run(RENDER, str(recorded), "--episode", "1", "--out-dir", str(tmp_path))
    assert result.returncode == 0, result.stderr
    duration = summaries[1].duration_cycles
    assert f"{duration} frames, one per 1 cycle(s), to {duration / 10:.1f} s" in result.stdout
    from PIL import Image
    with Image.open(tmp_path / "run_ep1.gif") as gif:
        assert gif.n_frames == duration
    assert (tmp_path / "run_ep1.png").stat().st_size > 10_000


def test_types_not_installed_are_skipped_with_a_warning(procs, tmp_path):
    from transfer_tools.bag import BagWriter
    bag = tmp_path / "mixed.mcap"
    with BagWriter(bag) as w:
        w.add_topic("/alien", "alien_msgs/msg/Probe", schema_data="uint8 level\n")
        for i in range(1, 4):
            w.write("/clock", {"clock": {"sec": i}}, i, type_name="rosgraph_msgs/msg/Clock")
            w.write("/alien", b"\x00\x01\x00\x00\x05", i)
    replay = procs.start(REPLAY, str(bag), "--fast")
    rc, stdout, stderr = procs.wait(replay, 120)
    assert rc == 0, stderr
    assert "replay: warning: skipping /alien: message type alien_msgs/msg/Probe is not " \
           "installed" in stderr.splitlines()
    assert int(DONE.search(stdout).group(1)) == 3
    result = run(REPLAY, str(bag), "--topics", "/alien")
    assert result.returncode == 1
    assert result.stderr.splitlines()[-1] == f"replay: error: {bag}: nothing to replay (no " \
                                             "topic of an installed type selected)"
