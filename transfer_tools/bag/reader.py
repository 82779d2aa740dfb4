"""Read rosbag2-convention MCAP files: check them, list topics, iterate (decoded) messages.

Every problem with the file is a one-line `BagError` naming the file: missing, not MCAP, another
profile, or truncated/unfinished (no footer or summary; `recover` salvages its finished chunks).
"""
from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple

from mcap.exceptions import McapError
from mcap.reader import SeekingReader
from mcap.stream_reader import CRCValidationError
from mcap_ros2._dynamic import generate_dynamic

from .errors import BagError, BagNotFoundError, NotMcapError, TruncatedBagError, WrongProfileError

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
    with open(path, "rb") as f:
        head = f.read(8 + 1 + 8 + 4)
        if len(head) < 8 or head[:8] != MAGIC:
            raise NotMcapError(f"{path}: not an MCAP file (bad magic)")
        if len(head) < 21 or head[8] != 0x01:
            raise TruncatedBagError(f"{path}: MCAP file cut short before its header; "
                                    + RECOVER_HINT.format(path))
        (length,) = struct.unpack("<Q", head[9:17])
        body = f.read(length - 4)
        if len(body) < length - 4:
            raise TruncatedBagError(f"{path}: MCAP file cut short in its header")
    (plen,) = struct.unpack("<I", head[17:21])
    profile = body[:plen].decode(errors="replace")
    (llen,) = struct.unpack("<I", body[plen:plen + 4])
    return profile, body[plen + 4:plen + 4 + llen].decode(errors="replace")


def check_bag(path: str | os.PathLike, profile: str = "ros2") -> Path:
    """Raise a one-line BagError unless `path` is a finished MCAP file of `profile`."""
    path = Path(path)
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


class BagReader:
    """A checked, finished ros2 MCAP bag: `topics` and `messages(topics=..., decode=...)`."""

    def __init__(self, path: str | os.PathLike):
        self.path = check_bag(path)
        self._decoders: dict[int, Any] = {}
        try:
            with open(self.path, "rb") as f:
                summary = SeekingReader(f).get_summary()
        except (McapError, struct.error, ValueError) as exc:
            raise TruncatedBagError(f"{self.path}: unreadable MCAP summary ({exc}); "
                                    + RECOVER_HINT.format(self.path)) from None
        self._schemas = dict(summary.schemas) if summary else {}
        self._channels = dict(summary.channels) if summary else {}
        self._counts = dict(summary.statistics.channel_message_counts) \
            if summary and summary.statistics else None

    @property
    def topics(self) -> dict[str, TopicInfo]:
        """Topic -> TopicInfo (type, message count, channel metadata)."""
        if self._counts is None:
            self._counts = {}
            for msg in self._iter(None, decode=False):
                cid = self._channel_of[msg.topic]
                self._counts[cid] = self._counts.get(cid, 0) + 1
        out = {}
        for cid, ch in self._channels.items():
            schema = self._schemas.get(ch.schema_id)
            out[ch.topic] = TopicInfo(ch.topic, schema.name if schema else "",
                                      self._counts.get(cid, 0), dict(ch.metadata))
        return out

    def schema_text(self, type_name: str) -> str | None:
        """The bag's ros2msg definition of a type (with nested definitions), None if absent."""
        schema = next((s for s in self._schemas.values() if s.name == type_name), None)
        return schema.data.decode(errors="replace") if schema is not None else None

    @property
    def _channel_of(self) -> dict[str, int]:
        return {ch.topic: cid for cid, ch in self._channels.items()}

    @property
    def message_count(self) -> int:
        """Total number of messages."""
        return sum(t.message_count for t in self.topics.values())

    def messages(self, topics: Iterable[str] | str | None = None,
                 decode: bool = True) -> Iterator[BagMessage]:
        """Messages in log-time order, optionally only of `topics`, decoded if `decode`."""
        if isinstance(topics, str):
            topics = [topics]
        yield from self._iter(None if topics is None else list(topics), decode)

    def _iter(self, topics: list[str] | None, decode: bool) -> Iterator[BagMessage]:
        try:
            with open(self.path, "rb") as f:
                reader = SeekingReader(f, validate_crcs=True)
                for schema, channel, msg in reader.iter_messages(topics=topics):
                    self._schemas.setdefault(channel.schema_id, schema)
                    self._channels.setdefault(channel.id, channel)
                    decoded = self._decode(schema, msg.data) if decode else None
                    yield BagMessage(channel.topic, schema.name if schema else "",
                                     msg.log_time, msg.publish_time, msg.data, decoded)
        except (McapError, CRCValidationError, struct.error, EOFError) as exc:
            raise TruncatedBagError(f"{self.path}: damaged MCAP data ({exc}); "
                                    + RECOVER_HINT.format(self.path)) from None

    def _decode(self, schema: Any, data: bytes) -> Any:
        if schema is None or schema.encoding != "ros2msg":
            raise BagError(f"{self.path}: cannot decode messages without a ros2msg schema")
        decoder = self._decoders.get(schema.id)
        if decoder is None:
            decoder = generate_dynamic(schema.name, schema.data.decode())[schema.name]
            self._decoders[schema.id] = decoder
        return decoder(data)


def read_messages(path: str | os.PathLike, topics: Iterable[str] | str | None = None,
                  decode: bool = True) -> Iterator[BagMessage]:
    """Shorthand: the (decoded) messages of one bag."""
    return BagReader(path).messages(topics, decode)
