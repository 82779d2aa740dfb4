"""rosbag2 bags: the bag directory, metadata.yaml and the MCAP records as rosbag2 (Jazzy) writes
them, read by rosbags (AnyReader, rosbags-convert); writes that never clobber or leave partials."""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader

from damaged_bags import TOTAL_MESSAGES, write_run_bag
from transfer_tools.bag import BagError, BagReader, BagWriter, recover
from transfer_tools.experience.table import read_experience, write_experience

TOPIC = "/keepaway/keeper_0/experience"
TYPE = "keepaway_msgs/msg/Experience"


@pytest.fixture(scope="module")
def bag_dir(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("rosbag2") / "run"
    write_run_bag(path)
    return path


def test_bag_directory_layout_and_metadata_yaml(bag_dir):
    assert sorted(p.name for p in bag_dir.iterdir()) == ["metadata.yaml", "run_0.mcap"]
    text = (bag_dir / "metadata.yaml").read_text()
    info = yaml.safe_load(text)["rosbag2_bagfile_information"]
    keys = ["version", "storage_identifier", "duration", "starting_time", "message_count",
            "topics_with_message_count", "compression_format", "compression_mode",
            "relative_file_paths", "files", "custom_data", "ros_distro"]
    assert list(info) == keys  # rosbag2_storage/yaml.hpp's order
    assert (info["version"], info["storage_identifier"], info["ros_distro"]) == (9, "mcap",
                                                                                 "jazzy")
    assert info["relative_file_paths"] == ["run_0.mcap"] and info["custom_data"] is None
    assert (info["compression_format"], info["compression_mode"]) == ("", "")
    assert info["message_count"] == TOTAL_MESSAGES == info["files"][0]["message_count"]
    times = [m.log_time_ns for m in BagReader(bag_dir).messages(decode=False)]
    assert info["starting_time"]["nanoseconds_since_epoch"] == min(times)
    assert info["duration"]["nanoseconds"] == max(times) - min(times)
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    exp = topics[TOPIC]
    assert list(exp["topic_metadata"]) == ["name", "type", "serialization_format",
                                           "offered_qos_profiles", "type_description_hash"]
    assert exp["topic_metadata"]["type"] == TYPE
    assert exp["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    (qos,) = exp["topic_metadata"]["offered_qos_profiles"]  # version 9: a YAML list, strings
    assert qos["history"] == "keep_last" and qos["reliability"] == "reliable"
    assert qos["deadline"] == {"sec": 9223372036, "nsec": 854775807}
    assert sum(t["message_count"] for t in topics.values()) == TOTAL_MESSAGES
    assert "\n    - topic_metadata:\n        name: /keepaway/" in text  # yaml-cpp block style
    assert '  compression_format: ""\n' in text and "  custom_data: ~\n" in text


def test_mcap_has_the_rosbag2_record_and_qos_metadata(bag_dir):
    with open(bag_dir / "run_0.mcap", "rb") as f:
        reader = make_reader(f)
        assert reader.get_header().profile == "ros2"
        records = [m for m in reader.iter_metadata() if m.name == "rosbag2"]
        summary = reader.get_summary()
    assert len(records) == 2  # written at open and at close, as rosbag2 does
    first, last = (yaml.safe_load(r.metadata["serialized_metadata"]) for r in records)
    assert set(records[0].metadata) == {"serialized_metadata"}
    assert first["message_count"] == 0 and last["message_count"] == TOTAL_MESSAGES
    assert last["ros_distro"] == "jazzy" and last["version"] == 9
    for channel in summary.channels.values():
        text = channel.metadata["offered_qos_profiles"]
        assert text.startswith("- history: keep_last\n  depth: 10\n  reliability: reliable")
        assert not text.endswith("\n")  # YAML::Dump leaves no final newline
        assert channel.metadata["topic_type_hash"].startswith("RIHS01_")


def test_rosbags_anyreader_decodes_every_message_of_the_directory(bag_dir):
    from rosbags.highlevel import AnyReader
    with AnyReader([bag_dir]) as reader:
        assert reader.message_count == TOTAL_MESSAGES
        decoded = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert len(decoded) == TOTAL_MESSAGES
    exp = [m for m in decoded if type(m).__name__.endswith("Experience")]
    assert [int(m.cycle) for m in exp[:3]] == [0, 1, 2]


def test_rosbags_convert_to_sqlite3(bag_dir, tmp_path):
    from rosbags.rosbag2 import Reader
    exe = Path(sys.executable).with_name("rosbags-convert")
    out = tmp_path / "converted"
    result = subprocess.run([str(exe), "--src", str(bag_dir), "--dst", str(out),
                             "--dst-storage", "sqlite3"], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    with Reader(out) as reader:
        assert reader.message_count == TOTAL_MESSAGES
        assert any(p.suffix == ".db3" for p in out.iterdir())


def test_every_reader_takes_a_directory_and_a_bare_mcap(bag_dir, tmp_path):
    bare = tmp_path / "bare.mcap"
    shutil.copy(bag_dir / "run_0.mcap", bare)
    for path in (bag_dir, bare, bag_dir / "run_0.mcap"):
        assert BagReader(path).message_count == TOTAL_MESSAGES
        assert len(read_experience(path)) == 40


def test_writers_never_replace_an_existing_bag(bag_dir, tmp_path):
    before = (bag_dir / "run_0.mcap").read_bytes()
    with pytest.raises(BagError, match="already exists"):
        BagWriter(bag_dir, atomic=True)
    with pytest.raises(BagError, match="already exists"):
        BagWriter(bag_dir)
    assert (bag_dir / "run_0.mcap").read_bytes() == before
    table = read_experience(bag_dir)
    target = tmp_path / "exp.mcap"
    write_experience(target, table)
    with pytest.raises(BagError, match="already exists"):
        write_experience(target, table)
    write_experience(target, table.select(table.episode == 0), overwrite=True)
    assert len(read_experience(target)) == int((table.episode == 0).sum())


def test_a_failed_atomic_write_leaves_nothing(tmp_path):
    target = tmp_path / "exp"
    with pytest.raises(RuntimeError):
        with BagWriter(target, atomic=True) as w:
            w.add_topic(TOPIC, TYPE)
            raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(BagError, match="cannot encode"):
        with BagWriter(tmp_path / "x.mcap", atomic=True) as w:
            w.write(TOPIC, {"cycle": "not a number"}, 0, type_name=TYPE)
    assert list(tmp_path.iterdir()) == []


KILLED = """
import sys, time
from transfer_tools.bag import BagWriter, WriterParams
w = BagWriter(sys.argv[1], WriterParams(chunk_size_bytes=4096), with_metadata=True)
msg = dict(agent="keeper_0", task="3v2", state=[1.0] * 13, action=0, q_values=[0.0] * 3)
for i in range(300):
    msg["cycle"] = i
    w.write("/keepaway/keeper_0/experience", msg, i, type_name="keepaway_msgs/msg/Experience")
w.flush()
w.write("/keepaway/keeper_0/experience", msg, 10**9)  # in the open chunk: lost by the kill
print("ready", flush=True)
time.sleep(60)
"""


def test_a_killed_writer_leaves_a_metadata_yaml_of_its_finished_chunks(tmp_path):
    from rosbags.highlevel import AnyReader
    run = tmp_path / "run"
    run.mkdir()
    proc = subprocess.Popen([sys.executable, "-c", KILLED, str(run / "run.mcap")],
                            stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        assert proc.stdout.readline().strip() == "ready"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
    info = yaml.safe_load((run / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["relative_file_paths"] == ["run.mcap"] and info["message_count"] == 300
    assert [t["topic_metadata"]["name"] for t in info["topics_with_message_count"]] == [TOPIC]
    assert sorted(p.name for p in run.iterdir()) == ["metadata.yaml", "run.mcap"]
    report = recover(run)  # rosbags (strict) needs the finished file: recover writes one
    assert report.output == tmp_path / "run.recovered" and report.messages == 300
    with AnyReader([report.output]) as reader:
        assert sum(1 for _ in reader.messages()) == 300


FULL = """
import signal, sys
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
from transfer_tools.bag import BagError, BagWriter, WriterParams
atomic = sys.argv[2] == "atomic"
w = BagWriter(sys.argv[1], WriterParams(chunk_size_bytes=4096), atomic=atomic)
msg = dict(agent="keeper_0", task="3v2", state=[0.5] * 13, action=0, q_values=[0.0] * 3)
try:
    for i in range(100000):
        msg["cycle"] = i
        msg["state"] = [float(i + k) for k in range(13)]
        w.write("/keepaway/keeper_0/experience", msg, i, type_name="keepaway_msgs/msg/Experience")
    w.close()
except BagError as e:
    print(e)
    sys.exit(1)
"""


@pytest.mark.parametrize("mode", ["recording", "atomic"])
def test_a_full_disk_gives_an_error_and_keeps_what_was_written(tmp_path, mode):
    import resource
    limit = 64 * 1024

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    target = tmp_path / "bag"
    result = subprocess.run([sys.executable, "-c", FULL, str(target), mode],
                            capture_output=True, text=True, timeout=300, preexec_fn=small_files)
    assert result.returncode == 1, result.stderr
    (line,) = result.stdout.splitlines()
    assert "file size limit reached while writing" in line
    if mode == "atomic":  # nothing under the final name, no temporary left
        assert list(tmp_path.iterdir()) == []
        return
    assert "finished with the" in line
    kept = int(line.split("finished with the ")[1].split()[0])
    reader = BagReader(target)
    assert kept > 0 and reader.message_count == kept
    assert sum(t.message_count for t in reader.topics.values()) == kept
    info = yaml.safe_load((target / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["message_count"] == kept
    assert sorted(p.name for p in target.iterdir()) == ["bag_0.mcap", "metadata.yaml"]
