"""Bad inputs of replay and the offline keeper: one-line errors, non-zero exits, before any ROS."""
from __future__ import annotations

import subprocess
import sys

import pytest
from mcap.writer import Writer

from keeper_agents.ros.offline_keeper import parse_args as offline_args
from transfer_tools.bag import BagReader, WriterParams, recover
from transfer_tools.replay.schedule import ReplayOptions, plan_replay, schedule
from transfer_tools.ros.replay_node import main as replay_main

from test_replay_schedule import write_game


def one_line_error(capsys, argv) -> str:
    assert replay_main(argv) == 1
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and captured.err.startswith("replay: error: ")
    return captured.err.strip()


def test_missing_file(tmp_path, capsys):
    bag = tmp_path / "nope.mcap"
    assert one_line_error(capsys, [str(bag)]) == f"replay: error: {bag}: no such bag file"


def test_not_an_mcap_file(tmp_path, capsys):
    bag = tmp_path / "notes.mcap"
    bag.write_text("these are not the bytes you are looking for\n")
    assert one_line_error(capsys, [str(bag)]) == \
        f"replay: error: {bag}: not an MCAP file (bad magic)"


def test_another_profile(tmp_path, capsys):
    bag = tmp_path / "ros1.mcap"
    with open(bag, "wb") as f:
        writer = Writer(f)
        writer.start(profile="ros1", library="test")
        writer.finish()
    assert one_line_error(capsys, [str(bag)]) == \
        f"replay: error: {bag}: MCAP profile is 'ros1', not 'ros2'"


@pytest.fixture
def truncated(tmp_path):
    """A game bag in small chunks, cut in the middle of its chunks (as a killed recorder)."""
    full = tmp_path / "full.mcap"
    write_game(full)
    small = tmp_path / "small.mcap"
    from transfer_tools.bag import BagWriter
    with BagWriter(small, WriterParams(chunk_size_bytes=60)) as w:
        reader = BagReader(full)
        for topic, info in reader.topics.items():
            w.add_topic(topic, info.type_name)
        for m in reader.messages(decode=False):
            w.write(m.topic, m.data, m.log_time_ns)
    data = small.read_bytes()
    from mcap.reader import make_reader
    with open(small, "rb") as f:
        chunks = sorted(make_reader(f).get_summary().chunk_indexes,
                        key=lambda c: c.chunk_start_offset)
    last = chunks[int(len(chunks) * 0.85)]  # cut inside a chunk 85% of the way through
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:last.chunk_start_offset + last.chunk_length // 2])
    return full, cut


def test_truncated_bag_then_recovered(truncated, tmp_path, capsys):
    full, cut = truncated
    err = one_line_error(capsys, [str(cut)])
    assert err.startswith(f"replay: error: {cut}: truncated or unfinished MCAP file") and \
        "ros2 run keepaway recover" in err
    report = recover(cut, tmp_path / "cut.recovered.mcap")
    assert 0 < report.messages < BagReader(full).message_count
    got = [i.data for i in schedule(plan_replay(BagReader(report.output), ReplayOptions()))]
    want = [m.data for m in BagReader(full).messages(decode=False)]
    assert got == want[:len(got)] and len(got) == report.messages


def test_unknown_topic(tmp_path, capsys):
    bag = tmp_path / "game.mcap"
    write_game(bag)
    assert one_line_error(capsys, [str(bag), "--topics", "/x"]).startswith(
        f"replay: error: {bag}: no topic /x in the bag; topics: /clock, /keepaway/episodes")


def test_bad_options_exit_2(tmp_path, capsys):
    for argv, message in ((["b.mcap", "--rate", "0"], "--rate must be > 0"),
                          (["b.mcap", "--rate", "2", "--fast"], "not allowed with argument"),
                          (["b.mcap", "--episodes", "3"], "episodes must look like FIRST:LAST")):
        with pytest.raises(SystemExit) as exc:
            replay_main(argv)
        assert exc.value.code == 2 and message in capsys.readouterr().err


def test_help_and_errors_need_no_ros(tmp_path):
    code = ("import sys\nfrom transfer_tools.ros.replay_node import main\n"
            f"assert main([{str(tmp_path / 'x.mcap')!r}]) == 1\n"
            "try:\n    main(['--help'])\nexcept SystemExit as e:\n    assert e.code == 0\n"
            "assert 'rclpy' not in sys.modules, 'rclpy imported'\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert "usage: replay" in result.stdout and "--rate" in result.stdout


def test_ros2_run_replay_reports_a_missing_bag(tmp_path):
    ros2 = f"{sys.prefix}/bin/ros2"
    result = subprocess.run([ros2, "run", "keepaway", "replay", str(tmp_path / "x.mcap")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert result.stderr == f"replay: error: {tmp_path / 'x.mcap'}: no such bag file\n"


@pytest.mark.parametrize("argv, message", [
    (["--method", "nope"], "unknown transfer method 'nope'; valid: ["),
    (["--target", "nope"], "nope"),
    (["--target-params", '{"bogus": 1}'], "bogus"),
    (["--agent", "taker_1"], "agent id must look like 'keeper_0'"),
    (["--method", "complexify"], "method complexify needs --source CHECKPOINT.npz"),
    (["--last", "0"], "argument --last: must be in [1"),
])
def test_offline_keeper_rejects_bad_options(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        offline_args(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and message in err.splitlines()[-1]
