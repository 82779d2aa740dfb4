"""Write rosbag2 bags with MCAP storage: `ros2` profile, `ros2msg` schemas, `cdr` messages.

Layout (transfer_tools.bag.layout): a bag directory (`metadata.yaml` + `<name>_0.mcap`) or a bare
`.mcap`. The MCAP file carries what rosbag2's MCAP plugin writes: the `rosbag2` metadata record
(at open and at close), channel metadata `offered_qos_profiles` and `topic_type_hash`.

Crash safety: schema and channel records go to the file outside chunks when a topic is added,
every finished chunk is handed to the OS at once (unbuffered file), and metadata.yaml is
rewritten atomically at open, for each new topic and after each chunk, so a killed writer
leaves every finished chunk readable and a metadata.yaml that lists them (`recover` completes
the file). A failed write (disk full, file-size limit) cuts the file back to its last complete
record and tries to finish it; the error names the file and what was kept.

`atomic=True` (tools that write a whole bag at once: collect, recover) writes under a temporary
name and renames on close, so no partial bag ever has the final name; on an error the
temporary files are removed. An existing bag is never replaced unless `overwrite=True`.
"""
from __future__ import annotations

import errno
import os
import shutil
import struct
import threading
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel, Chunk, ChunkIndex, DataEnd, Footer, Header, MessageIndex, Metadata,
    MetadataIndex, Schema, Statistics, SummaryOffset,
)

from .codec import Codec
from .errors import BagError
from .layout import output_files
from .metadata import (
    NO_TIME, RECORD_KEY, RECORD_NAME, BagMetadata, FileEntry, TopicEntry, metadata_yaml,
    serialized_metadata, write_atomic,
)
from .qos import QosProfile, parse_qos, qos_yaml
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
    entry: TopicEntry
    count: int = 0


_MESSAGE = struct.Struct("<BQHIQQ")  # opcode, length, channel, sequence, log time, publish time


@dataclass
class _Open:
    records: bytearray = field(default_factory=bytearray)  # the chunk's Message records
    index: dict[int, list[tuple[int, int]]] = field(default_factory=dict)
    start: int = 0
    end: int = 0
    count: int = 0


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


def _exists(path: Path) -> bool:
    return path.exists() or path.is_symlink()


class BagWriter:
    """Write a rosbag2 bag; `write()` takes CDR bytes or a message (plain values) to encode.

    `path`: `X.mcap` (bare file) or a bag directory. `with_metadata=True` with a `.mcap` path
    also writes metadata.yaml beside it (the recorder: its folder becomes the bag directory).
    """

    def __init__(self, path: str | os.PathLike, params: WriterParams | None = None, *,
                 with_metadata: bool | None = None, atomic: bool = False,
                 overwrite: bool = False):
        self.path = Path(path)
        self.params = params or WriterParams()
        if self.params.compression not in ("zstd", "none"):
            raise BagError(f"{self.path}: unknown compression {self.params.compression!r} "
                           "(valid: zstd, none)")
        if not self.params.chunk_size_bytes > 0:
            raise BagError(f"{self.path}: chunk size must be > 0")
        self.mcap_path, self.metadata_path = output_files(self.path, with_metadata)
        self.is_dir = self.mcap_path.parent == self.path
        if not overwrite:
            for p in (self.path, self.mcap_path, self.metadata_path):
                if p is not None and _exists(p) and not (p == self.path and self.is_dir
                                                         and not atomic and p.is_dir()):
                    raise BagError(f"{p}: already exists (not replaced; choose another "
                                   "output or remove it)")
        self.atomic, self.overwrite = atomic, overwrite
        self._tmp: Path | None = None
        if atomic:  # write everything under a hidden temporary name beside the target
            target = self.path if self.is_dir else self.mcap_path
            self._tmp = target.with_name(f".{target.name}.tmp{os.getpid()}")
            self._remove_tmp()
            if self.is_dir:
                self._tmp.mkdir(parents=True)
                self._file_path = self._tmp / self.mcap_path.name
                self._meta_path = self._tmp / self.metadata_path.name
            else:
                self._file_path = self._tmp
                self._meta_path = None if self.metadata_path is None else \
                    self.metadata_path.with_name(f".{self.metadata_path.name}.tmp{os.getpid()}")
        else:
            if self.is_dir:
                self.path.mkdir(parents=True, exist_ok=True)
            self._file_path, self._meta_path = self.mcap_path, self.metadata_path
        try:
            self._file = open(self._file_path, "wb", buffering=0)
        except OSError as exc:
            self._remove_tmp()
            raise BagError(f"{self.mcap_path}: cannot create ({exc.strerror or exc})") from None
        self._offset = 0
        self._good = 0  # file offset after the last complete record
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, Schema] = {}
        self._channels: list[Channel] = []
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._chunk = _Open()
        self._counts: dict[int, int] = {}
        self._flushed: dict[int, int] = {}
        self._times = [None, None]
        self._flushed_times = [None, None]
        self._compressor = zstandard.ZstdCompressor(level=self.params.zstd_level)
        self._codec: Codec | None = None
        self.closed = False
        self.failed: str | None = None
        self._lock = threading.RLock()
        try:
            self._emit(MAGIC + _record(Header(profile="ros2", library=LIBRARY)))
            self._emit_metadata_record(final=False)
            self._write_metadata_yaml()
        except BaseException:
            self.abort()
            raise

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
        self._check_open()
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
        entry = TopicEntry(topic, name, parse_qos(metadata.get("offered_qos_profiles", "")),
                           metadata.get("topic_type_hash", ""))
        self._channels.append(channel)
        self._topics[topic] = _Topic(channel.id, schema, entry)
        self._emit(_record(channel))
        self._write_metadata_yaml()

    @property
    def topics(self) -> dict[str, str]:
        """Registered topics -> their `pkg/msg/Type`."""
        return {t: info.schema.name for t, info in self._topics.items()}

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return sum(self._counts.values())

    # --- messages -----------------------------------------------------------------------------
    @_locked
    def write(self, topic: str, message: bytes | Any, log_time_ns: int,
              publish_time_ns: int | None = None, type_name: str | None = None) -> None:
        """Append one message: CDR bytes as they came off the wire, or plain values to encode."""
        self._check_open()
        if topic not in self._topics:
            if type_name is None:
                raise BagError(f"{self.path}: topic {topic!r} not added (call add_topic first)")
            self.add_topic(topic, type_name)
        info = self._topics[topic]
        if isinstance(message, (bytes, bytearray, memoryview)):
            data = bytes(message)
        else:
            data = self._encode(info.schema, message)
        log_time_ns = int(log_time_ns)
        chunk = self._chunk
        chunk.index.setdefault(info.channel_id, []).append((log_time_ns, len(chunk.records)))
        chunk.records += _MESSAGE.pack(Opcode.MESSAGE, 22 + len(data), info.channel_id,
                                       info.count & 0xFFFFFFFF, log_time_ns,
                                       log_time_ns if publish_time_ns is None
                                       else int(publish_time_ns))
        chunk.records += data
        info.count += 1
        chunk.start = log_time_ns if chunk.count == 0 else min(chunk.start, log_time_ns)
        chunk.end = max(chunk.end, log_time_ns)
        chunk.count += 1
        self._counts[info.channel_id] = self._counts.get(info.channel_id, 0) + 1
        lo, hi = self._times
        self._times = [log_time_ns if lo is None else min(lo, log_time_ns),
                       log_time_ns if hi is None else max(hi, log_time_ns)]
        if len(chunk.records) >= self.params.chunk_size_bytes:
            self.flush()

    def _encode(self, schema: Schema, message: Any) -> bytes:
        if self._codec is None:
            self._codec = Codec()
        try:
            self._codec.define(schema.name, schema.data.decode())
            return self._codec.encode(schema.name, message)
        except (TypeError, ValueError, KeyError, OverflowError) as exc:
            if isinstance(exc, BagError):
                raise
            raise BagError(f"{self.path}: cannot encode a {schema.name} message ({exc})") \
                from None

    @_locked
    def flush(self) -> None:
        """Finish the open chunk now (so a crash after this loses nothing written so far)."""
        chunk = self._chunk
        if chunk.count == 0 or self.closed:
            return
        self._check_open()
        raw = bytes(chunk.records)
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
        self._chunk = _Open()
        self._emit(chunk_bytes + indexes)
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=chunk.start, message_end_time=chunk.end, chunk_start_offset=start,
            chunk_length=len(chunk_bytes), message_index_offsets=offsets,
            message_index_length=len(indexes), compression=record.compression,
            compressed_size=len(compressed), uncompressed_size=len(raw)))
        if self.params.fsync_chunks:
            os.fsync(self._file.fileno())
        self._flushed = dict(self._counts)
        self._flushed_times = list(self._times)
        self._write_metadata_yaml()

    # --- closing ------------------------------------------------------------------------------
    @_locked
    def close(self) -> None:
        """Finish the last chunk, write the summary, indexes and footer, then metadata.yaml."""
        if self.closed:
            return
        if self.failed:
            self.abort()
            raise BagError(self.failed)
        try:
            self.flush()
            self._emit_metadata_record(final=True)
            self._emit(_record(DataEnd(data_section_crc=0)))
            self._emit(self._summary_and_footer())
            self._file.close()
            self._flushed, self._flushed_times = dict(self._counts), list(self._times)
            self._write_metadata_yaml()
        except BaseException:
            self.abort()
            raise
        self.closed = True
        if self.atomic:
            self._publish()

    @_locked
    def abort(self) -> None:
        """Stop writing. Atomic: remove the temporary files. Else: keep what is complete."""
        if self.closed:
            return
        self.closed = True
        try:
            self._file.close()
        except OSError:
            pass
        if self.atomic:
            self._remove_tmp()

    def _publish(self) -> None:
        """Move the finished temporary bag to its final name."""
        final = self.path if self.is_dir else self.mcap_path
        try:
            if self.is_dir and _exists(final):
                trash = final.with_name(f".{final.name}.old{os.getpid()}")
                os.rename(final, trash)
                os.rename(self._tmp, final)
                shutil.rmtree(trash, ignore_errors=True)
            else:
                os.replace(self._tmp, final)
                if self._meta_path is not None and not self.is_dir:
                    os.replace(self._meta_path, self.metadata_path)
        except OSError as exc:
            self._remove_tmp()
            raise BagError(f"{final}: cannot move the finished bag into place "
                           f"({exc.strerror or exc})") from None

    def _remove_tmp(self) -> None:
        for p in (self._tmp, getattr(self, "_meta_path", None) if self.atomic else None):
            if p is None or not _exists(p):
                continue
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p, ignore_errors=True)
            else:
                try:
                    p.unlink()
                except OSError:
                    pass

    def _summary_and_footer(self) -> bytes:
        summary_start = self._offset
        groups: list[tuple[int, bytes]] = [
            (Opcode.SCHEMA, b"".join(_record(s) for s in self._schemas.values())),
            (Opcode.CHANNEL, b"".join(_record(c) for c in self._channels)),
            (Opcode.STATISTICS, _record(self._statistics())),
            (Opcode.CHUNK_INDEX, b"".join(_record(i) for i in self._chunk_indexes)),
            (Opcode.METADATA_INDEX, b"".join(_record(i) for i in self._metadata_indexes)),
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
        return summary + _record(footer) + MAGIC

    def _statistics(self) -> Statistics:
        lo, hi = self._times
        return Statistics(
            message_count=sum(self._counts.values()), schema_count=len(self._schemas),
            channel_count=len(self._channels), attachment_count=0,
            metadata_count=len(self._metadata_indexes),
            chunk_count=len(self._chunk_indexes), message_start_time=lo or 0,
            message_end_time=hi or 0, channel_message_counts=dict(self._counts))

    # --- rosbag2 metadata ---------------------------------------------------------------------
    def bag_metadata(self, final: bool = True) -> BagMetadata:
        """rosbag2's BagMetadata of what is in the file (final: everything; else flushed)."""
        counts, (lo, hi) = (self._counts, self._times) if final else \
            (self._flushed, self._flushed_times)
        start = NO_TIME if lo is None else lo
        duration = 0 if lo is None else hi - lo
        total = sum(counts.get(t.channel_id, 0) for t in self._topics.values())
        topics = []
        for t in self._topics.values():
            e = t.entry
            topics.append(TopicEntry(e.name, e.type, e.offered_qos, e.type_hash,
                                     counts.get(t.channel_id, 0)))
        name = self.mcap_path.name
        return BagMetadata(files=[FileEntry(name, start, duration, total)], topics=topics,
                           starting_time_ns=start, duration_ns=duration, message_count=total)

    def _emit_metadata_record(self, final: bool) -> None:
        record = Metadata(name=RECORD_NAME,
                          metadata={RECORD_KEY: serialized_metadata(self.bag_metadata(final))})
        data, offset = _record(record), self._offset
        self._emit(data)
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=len(data),
                                                    name=RECORD_NAME))

    def _write_metadata_yaml(self) -> None:
        if self._meta_path is None:
            return
        try:
            write_atomic(self._meta_path, metadata_yaml(self.bag_metadata(final=False)))
        except OSError as exc:
            self._fail(exc, self._meta_path)

    # --- file output --------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self.failed:
            raise BagError(self.failed)
        if self.closed:
            raise BagError(f"{self.path}: bag already closed")

    def _write_all(self, data: bytes) -> None:
        view = memoryview(data)
        while view:
            written = self._file.write(view)
            view = view[written:]

    def _emit(self, data: bytes) -> None:
        try:
            self._write_all(data)
        except OSError as exc:
            self._fail(exc, self.mcap_path)
        self._offset += len(data)
        self._good = self._offset

    def _fail(self, exc: OSError, where: Path) -> None:
        """A write failed: cut the file back to its last complete record, finish it if possible."""
        full = exc.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT)
        what = "disk full" if exc.errno == errno.ENOSPC else \
            "file size limit reached" if exc.errno == errno.EFBIG else (exc.strerror or str(exc))
        kept = "nothing kept"
        if not self.atomic and not self.closed:
            kept = (f"{self._good} bytes kept ({sum(self._flushed.values())} messages in "
                    "complete chunks); `recover` it")
            self._offset = self._good
            self._counts, self._times = dict(self._flushed), list(self._flushed_times)
            data_end = _record(DataEnd(data_section_crc=0))
            no_summary = _record(Footer(summary_start=0, summary_offset_start=0,
                                        summary_crc=0)) + MAGIC
            for tail in (lambda: data_end + self._summary_and_footer(),
                         lambda: data_end + no_summary):  # the summary, else a bare ending
                try:
                    self._file.truncate(self._good)
                    self._file.seek(self._good)
                    self._write_all(tail())
                except OSError:
                    continue
                kept = (f"finished with the {sum(self._flushed.values())} messages of "
                        f"{len(self._chunk_indexes)} complete chunks")
                break
            else:
                try:
                    self._file.truncate(self._good)
                except OSError:
                    pass
        self.failed = f"{where}: {what} while writing ({kept})" if full else \
            f"{where}: write failed: {what} ({kept})"
        self.abort()
        raise BagError(self.failed) from None

    def __enter__(self) -> "BagWriter":
        return self

    def __exit__(self, exc_type, *exc: Any) -> None:
        if exc_type is not None and (self.atomic or self.failed):
            self.abort()
            return
        self.close()
