"""Read rosbag2 bags (a bag directory or a bare .mcap): check, list topics, iterate messages.

Every problem is a one-line `BagError` naming the file and, for damage, the chunk and offset:
missing, not MCAP, another profile, unfinished (no footer: `recover` salvages it), a chunk that
fails to decompress or its CRC, a message that does not decode. Messages come in log-time order
within each file, files in the order metadata.yaml lists them. Decoding uses the bag's own
definitions (rosbags' typesys), so no message package needs to be installed.
"""
from __future__ import annotations

import heapq
import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple

from mcap.opcode import Opcode
from mcap.reader import SeekingReader
from mcap.records import Channel, Message, Schema

from .codec import Codec
from .errors import (
    BagError, BagNotFoundError, CorruptBagError, NotMcapError, TruncatedBagError,
    WrongProfileError,
)
from .layout import find_bag
from .scan import ChunkContent, Damage, describe, read_chunk, walk

MAGIC = b"\x89MCAP0\r\n"
FOOTER_BYTES = 1 + 8 + 20  # opcode, length, summary_start, summary_offset_start, summary_crc
RECOVER_HINT = "recover it with `ros2 run keepaway recover {}`"


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a bag."""

    topic: str
    type_name: str  # pkg/msg/Type
    message_count: int
    metadata: dict[str, str]


class BagMessage(NamedTuple):
    """One message of a bag: raw CDR bytes and, when decoded, the message object."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    data: bytes
    message: Any


def read_header(path: Path) -> tuple[str, str]:
    """Check magic and header of an MCAP file; (profile, library)."""
    try:
        with open(path, "rb") as f:
            head = f.read(8 + 1 + 8 + 4)
            if len(head) < 8 or head[:8] != MAGIC:
                raise NotMcapError(f"{path}: not an MCAP file (bad magic)")
            if len(head) < 21 or head[8] != 0x01:
                raise TruncatedBagError(f"{path}: MCAP file cut short before its header; "
                                        + RECOVER_HINT.format(path))
            (length,) = struct.unpack("<Q", head[9:17])
            if length > 1 << 20:
                raise CorruptBagError(f"{path}: damaged MCAP header (length {length})")
            body = f.read(length - 4)
    except OSError as exc:
        raise BagError(f"{path}: cannot read ({exc.strerror or exc})") from None
    if len(body) < length - 4:
        raise TruncatedBagError(f"{path}: MCAP file cut short in its header")
    (plen,) = struct.unpack("<I", head[17:21])
    if plen > len(body) or plen + 4 > len(body):
        raise CorruptBagError(f"{path}: damaged MCAP header")
    profile = body[:plen].decode(errors="replace")
    (llen,) = struct.unpack("<I", body[plen:plen + 4])
    return profile, body[plen + 4:plen + 4 + llen].decode(errors="replace")


def check_file(path: Path, profile: str = "ros2") -> Path:
    """Raise a one-line BagError unless `path` is a finished MCAP file of `profile`."""
    if not path.exists():
        raise BagNotFoundError(f"{path}: no such bag file")
    if path.is_dir():
        raise NotMcapError(f"{path}: is a directory, not an MCAP file")
    found, _ = read_header(path)
    if found != profile:
        raise WrongProfileError(f"{path}: MCAP profile is {found or 'empty'!r}, "
                                f"not {profile!r}")
    size = path.stat().st_size
    with open(path, "rb") as f:
        f.seek(max(0, size - FOOTER_BYTES - 8))
        tail = f.read()
    if len(tail) < FOOTER_BYTES + 8 or tail[-8:] != MAGIC or tail[0] != 0x02:
        raise TruncatedBagError(f"{path}: truncated or unfinished MCAP file (no footer: the "
                                "writer did not close it); " + RECOVER_HINT.format(path))
    return path


def check_bag(path: str | os.PathLike, profile: str = "ros2") -> Path:
    """Raise a one-line BagError unless `path` is a bag whose files are finished MCAP files."""
    for f in find_bag(path).files:
        check_file(f, profile)
    return Path(path)


@dataclass(frozen=True)
class _ChunkRef:
    number: int  # 1-based in file order
    offset: int
    length: int
    start: int
    end: int
    channels: frozenset[int]  # from the message indexes; empty = unknown


class _File:
    """One checked MCAP file: its schemas, channels, counts and chunks."""

    def __init__(self, path: Path, hint: Path):
        self.path, self.hint = check_file(path), hint
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, Channel] = {}
        self.counts: dict[int, int] | None = None
        self.chunks: list[_ChunkRef] = []
        self.linear = False  # no usable summary: messages come from a walk over the file
        try:
            with open(path, "rb") as f:
                summary = SeekingReader(f, validate_crcs=True).get_summary()
        except Exception as exc:  # a damaged summary or footer  # noqa: BLE001
            raise CorruptBagError(f"{path}: damaged MCAP summary ({describe(exc)}); "
                                  + RECOVER_HINT.format(hint)) from None
        if summary is None or (not summary.chunk_indexes and summary.statistics is not None
                               and summary.statistics.message_count > 0):
            self._index_by_walk()
            return
        self.schemas, self.channels = dict(summary.schemas), dict(summary.channels)
        if summary.statistics is not None:
            self.counts = dict(summary.statistics.channel_message_counts)
        for number, ix in enumerate(sorted(summary.chunk_indexes,
                                           key=lambda c: c.chunk_start_offset), 1):
            self.chunks.append(_ChunkRef(number, ix.chunk_start_offset, ix.chunk_length,
                                         ix.message_start_time, ix.message_end_time,
                                         frozenset(ix.message_index_offsets)))

    def _index_by_walk(self) -> None:
        self.linear, self.counts = True, {}
        for item in self._walk():
            records = item.records if isinstance(item, ChunkContent) else [item]
            for r in records:
                if isinstance(r, Schema):
                    self.schemas.setdefault(r.id, r)
                elif isinstance(r, Channel):
                    self.channels.setdefault(r.id, r)
                elif isinstance(r, Message):
                    self.counts[r.channel_id] = self.counts.get(r.channel_id, 0) + 1

    def _walk(self) -> Iterator[Any]:
        data = self.path.read_bytes()
        for item in walk(data, len(MAGIC), tolerant=False):
            if isinstance(item, Damage):
                where = f"chunk {item.chunk} at offset {item.start}" if item.chunk \
                    else f"offset {item.start}"
                raise CorruptBagError(f"{self.path}: {where}: {item.what}; "
                                      + RECOVER_HINT.format(self.hint))
            yield item

    def load(self, f, ref: _ChunkRef) -> list:
        """The records of one chunk; CorruptBagError naming it if it is damaged."""
        try:
            f.seek(ref.offset)
            raw = f.read(ref.length)
            if len(raw) != ref.length or raw[0] != Opcode.CHUNK:
                raise ValueError("the summary's chunk index does not point at a chunk")
            (length,) = struct.unpack_from("<Q", raw, 1)
            if length + 9 != ref.length:
                raise ValueError("chunk length differs from its index")
            return read_chunk(memoryview(raw)[9:])
        except OSError as exc:
            raise BagError(f"{self.path}: cannot read ({exc.strerror or exc})") from None
        except Exception as exc:  # decompression, CRC, parse  # noqa: BLE001
            raise CorruptBagError(
                f"{self.path}: chunk {ref.number} of {len(self.chunks)} at offset {ref.offset} "
                f"is damaged ({describe(exc)}); " + RECOVER_HINT.format(self.hint)) from None

    def messages(self, ids: set[int] | None) -> Iterator[Message]:
        """This file's messages of channels `ids` (None: all), in log-time order."""
        if self.linear:
            for item in self._walk():
                records = item.records if isinstance(item, ChunkContent) else [item]
                for r in records:
                    if isinstance(r, Message) and (ids is None or r.channel_id in ids):
                        yield r
            return
        chunks = [c for c in self.chunks
                  if ids is None or not c.channels or c.channels & ids]
        chunks.sort(key=lambda c: (c.start, c.offset))
        heap: list = []
        with open(self.path, "rb") as f:
            for order, ref in enumerate(chunks):
                while heap and heap[0][0] <= ref.start:
                    yield heapq.heappop(heap)[3]
                for i, r in enumerate(self.load(f, ref)):
                    if isinstance(r, Message) and (ids is None or r.channel_id in ids):
                        heapq.heappush(heap, (r.log_time, order, i, r))
        while heap:
            yield heapq.heappop(heap)[3]


class BagReader:
    """A checked, finished bag (directory or .mcap): `topics`, `messages(topics, decode)`."""

    def __init__(self, path: str | os.PathLike):
        self.bag = find_bag(path)
        self.path = self.bag.path
        self._files = [_File(f, self.path) for f in self.bag.files]
        self._codec = Codec()

    @property
    def files(self) -> tuple[Path, ...]:
        """The bag's MCAP files."""
        return self.bag.files

    @property
    def topics(self) -> dict[str, TopicInfo]:
        """Topic -> TopicInfo (type, message count, channel metadata), over every file."""
        out: dict[str, TopicInfo] = {}
        for fi in self._files:
            if fi.counts is None:
                fi.counts = {}
                for m in fi.messages(None):
                    fi.counts[m.channel_id] = fi.counts.get(m.channel_id, 0) + 1
            for cid, ch in fi.channels.items():
                schema = fi.schemas.get(ch.schema_id)
                n = fi.counts.get(cid, 0)
                old = out.get(ch.topic)
                out[ch.topic] = TopicInfo(ch.topic, schema.name if schema else "",
                                          n + (old.message_count if old else 0),
                                          dict(old.metadata if old else ch.metadata))
        return out

    def schema_text(self, type_name: str) -> str | None:
        """The bag's ros2msg definition of a type (with nested definitions), None if absent."""
        for fi in self._files:
            schema = next((s for s in fi.schemas.values() if s.name == type_name), None)
            if schema is not None:
                return schema.data.decode(errors="replace")
        return None

    @property
    def message_count(self) -> int:
        """Total number of messages."""
        return sum(t.message_count for t in self.topics.values())

    def messages(self, topics: Iterable[str] | str | None = None,
                 decode: bool = True) -> Iterator[BagMessage]:
        """Messages in log-time order, optionally only of `topics`, decoded if `decode`."""
        if isinstance(topics, str):
            topics = [topics]
        wanted = None if topics is None else set(topics)
        for fi in self._files:
            ids = None if wanted is None else \
                {cid for cid, ch in fi.channels.items() if ch.topic in wanted}
            if ids is not None and not ids:
                continue
            for msg in fi.messages(ids):
                channel = fi.channels.get(msg.channel_id)
                if channel is None:
                    raise CorruptBagError(f"{fi.path}: message on unknown channel "
                                          f"{msg.channel_id}; " + RECOVER_HINT.format(self.path))
                schema = fi.schemas.get(channel.schema_id)
                type_name = schema.name if schema else ""
                decoded = self._decode(fi, schema, channel, msg) if decode else None
                yield BagMessage(channel.topic, type_name, msg.log_time, msg.publish_time,
                                 msg.data, decoded)

    def decode(self, type_name: str, data: bytes) -> Any:
        """Decode CDR bytes of one of the bag's types with the bag's own definition."""
        text = self.schema_text(type_name)
        if text is None:
            raise BagError(f"{self.path}: no definition of {type_name} in the bag")
        self._codec.define(type_name, text)
        try:
            return self._codec.decode(type_name, data)
        except Exception as exc:  # noqa: BLE001
            raise CorruptBagError(f"{self.path}: a {type_name} message does not decode "
                                  f"({describe(exc)})") from None

    def _decode(self, fi: _File, schema: Schema | None, channel: Channel, msg: Message) -> Any:
        if schema is None or schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
            raise BagError(f"{fi.path}: cannot decode {channel.topic}: not ros2msg/cdr")
        self._codec.define(schema.name, schema.data.decode(errors="replace"))
        try:
            return self._codec.decode(schema.name, msg.data)
        except Exception as exc:  # noqa: BLE001
            raise CorruptBagError(
                f"{fi.path}: message at {msg.log_time} ns on {channel.topic} does not decode as "
                f"{schema.name} ({describe(exc)})") from None


def read_messages(path: str | os.PathLike, topics: Iterable[str] | str | None = None,
                  decode: bool = True) -> Iterator[BagMessage]:
    """Shorthand: the (decoded) messages of one bag."""
    return BagReader(path).messages(topics, decode)
