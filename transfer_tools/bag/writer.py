"""MCAP writer in the rosbag2 conventions: `ros2` profile, `ros2msg` schemas, `cdr` messages.

Crash safety: schema and channel records go to the file (outside chunks) when a topic is added,
and every finished chunk is handed to the OS at once (unbuffered file), so a killed writer leaves
all earlier chunks in the file for `recover`. The summary and indexes are written by `close()`.
"""
from __future__ import annotations

import os
import struct
import threading
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel, Chunk, ChunkIndex, DataEnd, Footer, Header, Message, MessageIndex, Schema,
    Statistics, SummaryOffset,
)
from mcap_ros2._dynamic import serialize_dynamic

from .errors import BagError
from .qos import QosProfile, qos_yaml
from .schema import full_type_name, schema_text, type_hash

MAGIC = b"\x89MCAP0\r\n"
LIBRARY = "keepaway transfer_tools.bag"


@dataclass(frozen=True)
class WriterParams:
    """How a bag is written."""

    chunk_size_bytes: int = 512 * 1024  # uncompressed chunk size that closes a chunk
    compression: str = "zstd"  # zstd | none
    zstd_level: int = 3  # zstd compression level
    fsync_chunks: bool = False  # also fsync after each chunk (survives power loss, slower)


@dataclass
class _Topic:
    channel_id: int
    schema: Schema
    encoder: Any = None
    count: int = 0


@dataclass
class _Open:
    records: RecordBuilder = field(default_factory=RecordBuilder)
    index: dict[int, list[tuple[int, int]]] = field(default_factory=dict)
    start: int = 0
    end: int = 0
    count: int = 0


def _plain(value: Any) -> Any:
    """Numpy arrays/scalars in a message dict -> lists/Python numbers (the CDR encoder's input)."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)) and value and isinstance(value[0], (dict, np.ndarray)):
        return [_plain(v) for v in value]
    return value


def _locked(method):
    """Serialise calls of a writer method (a recorder may write from several threads)."""
    def run(self, *args, **kwargs):
        with self._lock:
            return method(self, *args, **kwargs)
    run.__doc__, run.__name__ = method.__doc__, method.__name__
    return run


def _record(record: Any) -> bytes:
    builder = RecordBuilder()
    record.write(builder)
    return builder.end()


class BagWriter:
    """Write a rosbag2-compatible MCAP file; `write()` takes CDR bytes or a message to encode."""

    def __init__(self, path: str | os.PathLike, params: WriterParams | None = None):
        self.path = Path(path)
        self.params = params or WriterParams()
        if self.params.compression not in ("zstd", "none"):
            raise BagError(f"{self.path}: unknown compression {self.params.compression!r} "
                           "(valid: zstd, none)")
        self._file = open(self.path, "wb", buffering=0)
        self._offset = 0
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, Schema] = {}
        self._channels: list[Channel] = []
        self._chunk_indexes: list[ChunkIndex] = []
        self._chunk = _Open()
        self._counts: dict[int, int] = {}
        self._times = [None, None]
        self._compressor = zstandard.ZstdCompressor(level=self.params.zstd_level)
        self.closed = False
        self._lock = threading.RLock()
        self._emit(MAGIC + _record(Header(profile="ros2", library=LIBRARY)))

    # --- topics -------------------------------------------------------------------------------
    @_locked
    def add_topic(self, topic: str, type_name: str, qos: list[QosProfile] | str | None = None,
                  schema_data: str | None = None, metadata: dict[str, str] | None = None) -> None:
        """Register a topic of `pkg/msg/Type` (schema from the installed .msg unless given).

        `qos` is a list of profiles or the YAML text a recorder got from the publishers;
        `metadata` replaces the whole channel metadata (used by `recover`).
        """
        if topic in self._topics:
            return
        name = full_type_name(type_name)
        schema = self._schemas.get(name)
        if schema is None:
            text = schema_data if schema_data is not None else schema_text(name)
            schema = Schema(id=len(self._schemas) + 1, name=name, encoding="ros2msg",
                            data=text.encode())
            self._schemas[name] = schema
            self._emit(_record(schema))
        if metadata is None:
            metadata = {
                "offered_qos_profiles": qos if isinstance(qos, str) else qos_yaml(qos),
                "topic_type_hash": type_hash(name) if schema_data is None else "",
            }
        channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding="cdr",
                          schema_id=schema.id, metadata=metadata)
        self._channels.append(channel)
        self._topics[topic] = _Topic(channel.id, schema)
        self._emit(_record(channel))

    @property
    def topics(self) -> dict[str, str]:
        """Registered topics -> their `pkg/msg/Type`."""
        return {t: info.schema.name for t, info in self._topics.items()}

    # --- messages -----------------------------------------------------------------------------
    @_locked
    def write(self, topic: str, message: bytes | Any, log_time_ns: int,
              publish_time_ns: int | None = None, type_name: str | None = None) -> None:
        """Append one message: CDR bytes as they came off the wire, or a dict/object to encode."""
        if self.closed:
            raise BagError(f"{self.path}: bag already closed")
        if topic not in self._topics:
            if type_name is None:
                raise BagError(f"{self.path}: topic {topic!r} not added (call add_topic first)")
            self.add_topic(topic, type_name)
        info = self._topics[topic]
        if isinstance(message, (bytes, bytearray, memoryview)):
            data = bytes(message)
        else:
            if info.encoder is None:
                info.encoder = serialize_dynamic(info.schema.name, info.schema.data.decode())[
                    info.schema.name]
            data = info.encoder(_plain(message))
        log_time_ns = int(log_time_ns)
        record = Message(channel_id=info.channel_id, log_time=log_time_ns, data=data,
                         publish_time=log_time_ns if publish_time_ns is None
                         else int(publish_time_ns), sequence=info.count)
        info.count += 1
        chunk = self._chunk
        chunk.index.setdefault(info.channel_id, []).append((log_time_ns, chunk.records.count))
        record.write(chunk.records)
        chunk.start = log_time_ns if chunk.count == 0 else min(chunk.start, log_time_ns)
        chunk.end = max(chunk.end, log_time_ns)
        chunk.count += 1
        self._counts[info.channel_id] = self._counts.get(info.channel_id, 0) + 1
        lo, hi = self._times
        self._times = [log_time_ns if lo is None else min(lo, log_time_ns),
                       log_time_ns if hi is None else max(hi, log_time_ns)]
        if chunk.records.count >= self.params.chunk_size_bytes:
            self.flush()

    @_locked
    def flush(self) -> None:
        """Finish the open chunk now (so a crash after this loses nothing written so far)."""
        chunk = self._chunk
        if chunk.count == 0:
            return
        raw = chunk.records.end()
        compressed = self._compressor.compress(raw) if self.params.compression == "zstd" else raw
        record = Chunk(compression="" if self.params.compression == "none" else "zstd",
                       data=compressed, message_start_time=chunk.start,
                       message_end_time=chunk.end, uncompressed_crc=zlib.crc32(raw),
                       uncompressed_size=len(raw))
        chunk_bytes = _record(record)
        start = self._offset
        offsets, indexes = {}, b""
        for channel_id, entries in sorted(chunk.index.items()):
            offsets[channel_id] = start + len(chunk_bytes) + len(indexes)
            indexes += _record(MessageIndex(channel_id=channel_id, records=entries))
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=chunk.start, message_end_time=chunk.end, chunk_start_offset=start,
            chunk_length=len(chunk_bytes), message_index_offsets=offsets,
            message_index_length=len(indexes), compression=record.compression,
            compressed_size=len(compressed), uncompressed_size=len(raw)))
        self._emit(chunk_bytes + indexes)
        if self.params.fsync_chunks:
            os.fsync(self._file.fileno())
        self._chunk = _Open()

    # --- closing ------------------------------------------------------------------------------
    @_locked
    def close(self) -> None:
        """Finish the last chunk and write the summary, indexes and footer."""
        if self.closed:
            return
        self.flush()
        self._emit(_record(DataEnd(data_section_crc=0)))
        summary_start = self._offset
        groups: list[tuple[int, bytes]] = [
            (Opcode.SCHEMA, b"".join(_record(s) for s in self._schemas.values())),
            (Opcode.CHANNEL, b"".join(_record(c) for c in self._channels)),
            (Opcode.STATISTICS, _record(self._statistics())),
            (Opcode.CHUNK_INDEX, b"".join(_record(i) for i in self._chunk_indexes)),
        ]
        summary, offsets = b"", b""
        for opcode, data in groups:
            if data:
                offsets += _record(SummaryOffset(group_opcode=opcode,
                                                 group_start=summary_start + len(summary),
                                                 group_length=len(data)))
                summary += data
        offset_start = summary_start + len(summary)
        summary += offsets
        crc = zlib.crc32(summary)
        crc = zlib.crc32(struct.pack("<BQQQ", Opcode.FOOTER, 20, summary_start, offset_start),
                         crc)
        footer = Footer(summary_start=summary_start, summary_offset_start=offset_start,
                        summary_crc=crc)
        self._emit(summary + _record(footer) + MAGIC)
        self._file.close()
        self.closed = True

    def _statistics(self) -> Statistics:
        lo, hi = self._times
        return Statistics(
            message_count=sum(self._counts.values()), schema_count=len(self._schemas),
            channel_count=len(self._channels), attachment_count=0, metadata_count=0,
            chunk_count=len(self._chunk_indexes), message_start_time=lo or 0,
            message_end_time=hi or 0, channel_message_counts=dict(self._counts))

    def _emit(self, data: bytes) -> None:
        view = memoryview(data)
        while view:
            written = self._file.write(view)
            view = view[written:]
        self._offset += len(data)

    def __enter__(self) -> "BagWriter":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
