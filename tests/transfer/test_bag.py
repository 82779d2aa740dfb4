"""MCAP bags: rosbag2 conventions, two independent readers, error cases, crash recovery."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.writer import Writer as PlainMcapWriter
from mcap_ros2.decoder import DecoderFactory

from transfer_tools.bag import (
    BagNotFoundError, BagReader, BagWriter, NotMcapError, NothingToRecoverError,
    TruncatedBagError, UnknownTypeError, WrongProfileError, recover, schema_text,
)
from transfer_tools.cli.recover import main as recover_main

TOPIC = "/keepaway/keeper_0/experience"
TYPE = "keepaway_msgs/msg/Experience"


def test_schema_has_nested_definitions():
    text = schema_text(TYPE)
    assert text.startswith("# One SMDP experience tuple")
    assert "\n" + "=" * 80 + "\nMSG: builtin_interfaces/Time\n" in text
    assert text.count("MSG: ") == 1


def test_schema_of_unknown_type_is_rejected():
    with pytest.raises(UnknownTypeError, match="not_a_pkg"):
        schema_text("not_a_pkg/msg/Nope")


def test_mcap_reader_sees_ros2_conventions(small_bag, make_experience):
    with open(small_bag, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary.statistics.message_count == 50
        assert summary.statistics.chunk_count == 5
        assert all(ix.compression == "zstd" for ix in summary.chunk_indexes)
        (channel,) = summary.channels.values()
        schema = summary.schemas[channel.schema_id]
        assert (channel.topic, channel.message_encoding) == (TOPIC, "cdr")
        assert (schema.name, schema.encoding) == (TYPE, "ros2msg")
        assert "keep_last" in channel.metadata["offered_qos_profiles"]
        assert channel.metadata["topic_type_hash"].startswith("RIHS01_")
        decoded = [m for _, _, _, m in reader.iter_decoded_messages()]
    assert len(decoded) == 50
    expected = make_experience(17)
    assert decoded[17].state == expected["state"]
    assert decoded[17].stamp.nanosec == expected["stamp"]["nanosec"]


def _rosbags_types(text: str, type_name: str) -> dict:
    from rosbags.typesys import get_types_from_msg
    parts = text.split("=" * 80 + "\n")
    types = dict(get_types_from_msg(parts[0], type_name))
    for part in parts[1:]:
        head, _, body = part.partition("\n")
        pkg, name = head.removeprefix("MSG: ").split("/")
        types.update(get_types_from_msg(body, f"{pkg}/msg/{name}"))
    return types


def test_rosbags_reader_reads_the_bag(small_bag, make_experience):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore
    store = get_typestore(Stores.EMPTY)
    with Reader(small_bag) as reader:
        (conn,) = reader.connections
        assert (conn.topic, conn.msgtype, conn.msgcount) == (TOPIC, TYPE, 50)
        assert conn.ext.offered_qos_profiles[0].depth == 10
        store.register(_rosbags_types(conn.msgdef.data, conn.msgtype))
        msgs = [store.deserialize_cdr(raw, conn.msgtype) for _, _, raw in reader.messages()]
    assert [m.cycle for m in msgs] == [make_experience(i)["cycle"] for i in range(50)]
    assert list(msgs[9].state) == make_experience(9)["state"]
    assert math.isclose(msgs[9].region_size_m, 20.0)


def test_raw_cdr_bytes_are_stored_unchanged(tmp_path, small_bag):
    raw = [m.data for m in BagReader(small_bag).messages(decode=False)]
    out = tmp_path / "raw.mcap"
    with BagWriter(out) as writer:
        writer.add_topic(TOPIC, TYPE)
        for i, data in enumerate(raw):
            writer.write(TOPIC, data, log_time_ns=i)
    again = list(BagReader(out).messages())
    assert [m.data for m in again] == raw
    assert again[3].message.cycle == 3


def test_writer_encodes_numpy_arrays(tmp_path, make_experience):
    import numpy as np
    msg = make_experience(4)
    msg["state"] = np.array(msg["state"])
    out = tmp_path / "np.mcap"
    with BagWriter(out) as writer:
        writer.write(TOPIC, msg, log_time_ns=0, type_name=TYPE)
    (got,) = BagReader(out).messages()
    assert got.message.state.tolist() == msg["state"].tolist()


def test_topic_filter(tmp_path, make_experience):
    out = tmp_path / "two.mcap"
    other = "/keepaway/keeper_1/experience"
    with BagWriter(out) as writer:
        for i in range(6):
            writer.write(TOPIC if i % 3 else other, make_experience(i), i, type_name=TYPE)
    reader = BagReader(out)
    assert {t: info.message_count for t, info in reader.topics.items()} == {TOPIC: 4, other: 2}
    assert [m.message.cycle for m in reader.messages(topics=other)] == [0, 3]


def test_missing_file(tmp_path):
    with pytest.raises(BagNotFoundError, match="nope.mcap: no such bag file"):
        BagReader(tmp_path / "nope.mcap")


def test_not_mcap(tmp_path):
    path = tmp_path / "text.mcap"
    path.write_text("hello, not a bag\n")
    with pytest.raises(NotMcapError, match="text.mcap: not an MCAP file"):
        BagReader(path)


def test_other_profile(tmp_path):
    path = tmp_path / "plain.mcap"
    with open(path, "wb") as f:
        writer = PlainMcapWriter(f)
        writer.start(profile="x-custom", library="test")
        writer.finish()
    with pytest.raises(WrongProfileError, match="plain.mcap: MCAP profile is 'x-custom'"):
        BagReader(path)


def _chunk_offsets(path: Path) -> list[tuple[int, int]]:
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    return [(ix.chunk_start_offset, ix.chunk_length) for ix in summary.chunk_indexes]


def test_truncated_bag_rejected_then_recovered(tmp_path, small_bag):
    (start, length) = _chunk_offsets(small_bag)[3]
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(small_bag.read_bytes()[: start + length // 2])  # inside the 4th chunk
    with pytest.raises(TruncatedBagError, match="cut.mcap: truncated or unfinished.*recover"):
        BagReader(cut)
    report = recover(cut)
    assert (report.messages, report.chunks, report.complete) == (30, 3, False)
    recovered = BagReader(report.output)
    assert [m.message.cycle for m in recovered.messages()] == [i % 7 for i in range(30)]
    assert recovered.topics[TOPIC].metadata["topic_type_hash"].startswith("RIHS01_")


def test_recover_cli(tmp_path, small_bag, capsys):
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(small_bag.read_bytes()[:-100])  # footer and summary gone
    out = tmp_path / "fixed.mcap"
    assert recover_main([str(cut), "-o", str(out)]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    assert line.startswith("recovered 50 messages in 5 chunks from ")
    assert BagReader(out).message_count == 50


def test_recover_cli_errors(tmp_path, capsys):
    assert recover_main([str(tmp_path / "missing.mcap")]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("recover: error:") and "missing.mcap" in err and "\n" not in err
    head = tmp_path / "head.mcap"
    with BagWriter(head) as writer:
        writer.add_topic(TOPIC, TYPE)
    head.write_bytes(head.read_bytes()[:-40])
    with pytest.raises(NothingToRecoverError, match="head.mcap: nothing to recover"):
        recover(head)


WRITER_SCRIPT = """
import sys, time
from transfer_tools.bag import BagWriter, WriterParams
w = BagWriter(sys.argv[1], WriterParams(chunk_size_bytes=4096))
w.add_topic("/keepaway/keeper_0/experience", "keepaway_msgs/msg/Experience")
msg = dict(agent="keeper_0", task="3v2", state=[1.0] * 13, action=0, q_values=[0.0] * 3)
for i in range(int(sys.argv[2])):
    msg["cycle"] = i
    w.write("/keepaway/keeper_0/experience", msg, log_time_ns=i)
w.flush()
for i in range(7):  # left in the open chunk: lost by the kill
    w.write("/keepaway/keeper_0/experience", msg, log_time_ns=10**9 + i)
print("ready", flush=True)
time.sleep(60)
"""


def test_writer_killed_by_sigkill_is_recoverable(tmp_path):
    path = tmp_path / "killed.mcap"
    proc = subprocess.Popen([sys.executable, "-c", WRITER_SCRIPT, str(path), "400"],
                            stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        assert proc.stdout.readline().strip() == "ready"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    with pytest.raises(TruncatedBagError, match="killed.mcap"):
        BagReader(path)
    report = recover(path)
    assert report.messages == 400 and report.chunks > 1
    cycles = [m.message.cycle for m in BagReader(report.output).messages()]
    assert cycles == list(range(400))
