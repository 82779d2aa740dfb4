"""Damaged-bag fixtures: one synthetic run bag (4 chunks) and every kind of damage to it.

Each fixture knows which messages are intact, so a reader's partial read can be checked.
"""
from __future__ import annotations

import shutil
import struct
from dataclasses import dataclass
from pathlib import Path

from mcap.reader import make_reader

from transfer_tools.bag import BagWriter, WriterParams

EXP = "/keepaway/keeper_0/experience"
FIELD = "/keepaway/field"
EPISODES = "/keepaway/episodes"
CLOCK = "/clock"
PER_CHUNK = 30  # messages per chunk (cycles x 3 topics, plus episode ends)
CHUNKS = 4
TOTAL_MESSAGES = 122  # 4 chunks x 30, plus two episode ends
MAGIC = b"\x89MCAP0\r\n"


def _experience(i: int) -> dict:
    return dict(stamp=dict(sec=i // 10, nanosec=(i % 10) * 100_000_000), agent="keeper_0",
                episode=i // 20, cycle=i % 20, task="3v2", num_keepers=3, num_takers=2,
                region_size_m=20.0, representation="cmac",
                state=[float(i + k) for k in range(13)], action=i % 3, reward=1,
                terminal=False, q_values=[1.0, 2.0, 3.0], q_chosen=float(i))


def _markers(i: int) -> dict:
    stamp = dict(sec=i // 10, nanosec=(i % 10) * 100_000_000)
    def marker(ns, points):
        return dict(header=dict(stamp=stamp, frame_id="field"), ns=ns, id=0, type=8,
                    points=[dict(x=x, y=y, z=0.0) for x, y in points],
                    pose=dict(position=dict(x=0.1 * i, y=0.0, z=0.0),
                              orientation=dict(w=1.0)))
    return dict(markers=[marker("keepers", [(1.0, 2.0), (3.0, 4.0), (5.0, 6.0)]),
                         marker("takers", [(0.0, 0.0), (1.0, 1.0)]),
                         marker("ball", []),
                         marker("region", [(-10.0, -10.0), (10.0, 10.0)])])


def write_run_bag(path: Path) -> dict[str, list[int]]:
    """A 4-chunk run bag (experience, field markers, /clock, episode ends); chunk -> times."""
    times: dict[int, list[int]] = {}
    with BagWriter(path, WriterParams(chunk_size_bytes=1 << 30)) as w:
        w.add_topic(CLOCK, "rosgraph_msgs/msg/Clock")
        w.add_topic(EXP, "keepaway_msgs/msg/Experience")
        w.add_topic(FIELD, "visualization_msgs/msg/MarkerArray")
        w.add_topic(EPISODES, "keepaway_msgs/msg/EpisodeSummary")
        i = 0
        for chunk in range(CHUNKS):
            for _ in range(PER_CHUNK // 3):
                t = i * 100_000_000
                stamp = dict(sec=i // 10, nanosec=(i % 10) * 100_000_000)
                w.write(CLOCK, dict(clock=stamp), t)
                w.write(EXP, _experience(i), t)
                w.write(FIELD, _markers(i), t)
                times.setdefault(chunk, []).extend([t, t, t])
                i += 1
                if i % 20 == 0:
                    w.write(EPISODES, dict(stamp=stamp, episode=i // 20 - 1, duration_cycles=20,
                                           end_reason=2), t)
                    times[chunk].append(t)
            w.flush()
    return times


def chunk_spans(path: Path) -> list[tuple[int, int]]:
    """(offset, length) of each chunk record, in file order."""
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    return sorted((c.chunk_start_offset, c.chunk_length) for c in summary.chunk_indexes)


@dataclass(frozen=True)
class Fixture:
    """A damaged copy of the run bag and what a full recovery must give."""

    name: str
    path: Path  # a .mcap file or a bag directory
    intact: int | None  # messages in intact chunks (None: nothing recoverable)


def _flip(data: bytearray, pos: int) -> None:
    data[pos] ^= 0x10


def build_fixtures(root: Path) -> list[Fixture]:
    """Every damage fixture under root (built once per session)."""
    base = root / "base.mcap"
    times = write_run_bag(base)
    counts = [len(times[c]) for c in range(CHUNKS)]
    total = sum(counts)
    spans = chunk_spans(base)
    data = base.read_bytes()
    out: list[Fixture] = []

    def emit(name: str, content: bytes, intact: int | None) -> None:
        path = root / f"{name}.mcap"
        path.write_bytes(content)
        out.append(Fixture(name, path, intact))

    for k, (off, length) in enumerate(spans):  # one flipped bit in the data of each chunk
        d = bytearray(data)
        _flip(d, off + length // 2)
        emit(f"bitflip_chunk{k + 1}", bytes(d), total - counts[k])
    off, length = spans[1]  # the zstd frame magic of chunk 2: zstd fails before the CRC check
    d = bytearray(data)
    body = off + 9 + 8 + 8 + 8 + 4 + 4 + len("zstd") + 8
    assert bytes(d[body:body + 4]) == b"\x28\xb5\x2f\xfd"
    d[body:body + 4] = b"\x00\x00\x00\x00"
    emit("zstd_corrupt_chunk2", bytes(d), total - counts[1])
    d = bytearray(data)  # chunk 3's length field: the walk must resynchronise
    struct.pack_into("<Q", d, spans[2][0] + 1, 1 << 40)
    emit("length_corrupt_chunk3", bytes(d), total - counts[2])
    ends = [o + n for o, n in spans]
    data_end = ends[-1]  # walk the records after the last chunk to the DataEnd record
    while data[data_end] != 0x0F:
        data_end += 9 + struct.unpack_from("<Q", data, data_end + 1)[0]
    cuts = {"in_header": 20, "in_chunk1": spans[0][0] + spans[0][1] // 3,
            "after_chunk1": ends[0], "in_chunk2": spans[1][0] + 50,
            "in_chunk4": spans[3][0] + spans[3][1] - 5, "before_summary": data_end,
            "in_summary": data_end + 40, "footer_gone": len(data) - 20,
            "magic_gone": len(data) - 3}
    for name, cut in cuts.items():
        whole = sum(c for c, e in zip(counts, ends) if e <= cut)
        emit(f"truncated_{name}", data[:cut], whole or None)
    # finished, but without a summary: data section, DataEnd, an empty footer
    no_summary = data[:data_end] + data[data_end:data_end + 13] + bytes([0x02]) + \
        struct.pack("<QQQI", 20, 0, 0, 0) + MAGIC
    emit("no_summary", no_summary, total)
    emit("empty_file", b"", None)
    emit("not_mcap", b"this is not a bag\n" * 10, None)
    bag_dir = root / "dir_without_metadata"  # a bag directory whose metadata.yaml is gone
    bag_dir.mkdir()
    shutil.copy(base, bag_dir / "dir_without_metadata_0.mcap")
    out.append(Fixture("dir_without_metadata", bag_dir, total))
    bad_meta = root / "dir_bad_metadata"
    bad_meta.mkdir()
    shutil.copy(base, bad_meta / "dir_bad_metadata_0.mcap")
    (bad_meta / "metadata.yaml").write_text("rosbag2_bagfile_information: [unclosed\n")
    out.append(Fixture("dir_bad_metadata", bad_meta, total))
    flipped_dir = root / "dir_bitflip_chunk2"  # a bag directory with its metadata.yaml
    write_run_bag(flipped_dir)
    inner = flipped_dir / "dir_bitflip_chunk2_0.mcap"
    d = bytearray(inner.read_bytes())
    o, n = chunk_spans(inner)[1]
    _flip(d, o + n // 2)
    inner.write_bytes(bytes(d))
    out.append(Fixture("dir_bitflip_chunk2", flipped_dir, total - counts[1]))
    return out
