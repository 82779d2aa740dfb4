"""Salvage the finished chunks of an MCAP file cut short (e.g. a recorder killed by SIGKILL).

Records are scanned from the start; the scan stops at the first record that is incomplete or whose
chunk fails its CRC. Schemas, channels (with their metadata) and the messages of every complete
chunk are written to a new, finished bag.
"""
from __future__ import annotations

import io
import os
import struct
from dataclasses import dataclass, field
from pathlib import Path

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Message, Schema
from mcap.stream_reader import breakup_chunk

from .errors import (
    BagNotFoundError, NothingToRecoverError, NotMcapError, TruncatedBagError, WrongProfileError,
)
from .reader import MAGIC, read_header
from .writer import BagWriter, WriterParams


@dataclass
class RecoveryReport:
    """What `recover` salvaged."""

    source: Path
    output: Path
    messages: int = 0
    chunks: int = 0
    bytes_read: int = 0  # bytes of the source scanned up to the last good record
    bytes_lost: int = 0  # bytes after it
    complete: bool = False  # the source was already a finished file
    topics: dict[str, int] = field(default_factory=dict)

    def summary(self) -> str:
        """One line for the CLI."""
        state = "was complete" if self.complete else f"lost {self.bytes_lost} trailing bytes"
        return (f"recovered {self.messages} messages in {self.chunks} chunks from {self.source} "
                f"({state}) -> {self.output}")


def default_output(source: Path) -> Path:
    """`run.mcap` -> `run.recovered.mcap` beside it."""
    return source.with_name(source.stem + ".recovered.mcap")


def _scan(data: bytes, report: RecoveryReport):
    """Yield the good top-level records; stops at the first incomplete or bad one."""
    pos = len(MAGIC)
    while pos + 9 <= len(data):
        opcode = data[pos]
        (length,) = struct.unpack_from("<Q", data, pos + 1)
        end = pos + 9 + length
        if end > len(data):
            break
        body = data[pos + 9:end]
        if opcode == Opcode.CHUNK:
            try:
                chunk = Chunk.read(ReadDataStream(io.BytesIO(body)))
                records = breakup_chunk(chunk, validate_crc=True)
            except Exception:  # a damaged final chunk ends the scan  # noqa: BLE001
                break
            report.chunks += 1
            yield from records
        elif opcode == Opcode.SCHEMA:
            yield Schema.read(ReadDataStream(io.BytesIO(body)))
        elif opcode == Opcode.CHANNEL:
            yield Channel.read(ReadDataStream(io.BytesIO(body)))
        elif opcode == Opcode.MESSAGE:
            yield Message.read(ReadDataStream(io.BytesIO(body)), length)
        elif opcode in (Opcode.DATA_END, Opcode.FOOTER):
            report.complete = data.endswith(MAGIC)
            report.bytes_read = end
            return
        report.bytes_read = end
        pos = end


def recover(source: str | os.PathLike, output: str | os.PathLike | None = None,
            params: WriterParams | None = None) -> RecoveryReport:
    """Write the complete chunks of `source` to `output` (default `<stem>.recovered.mcap`)."""
    source = Path(source)
    if not source.is_file():
        raise BagNotFoundError(f"{source}: no such bag file")
    output = Path(output) if output is not None else default_output(source)
    if output.resolve() == source.resolve():
        raise NotMcapError(f"{source}: recovery output must differ from the source")
    data = source.read_bytes()
    if data[:8] != MAGIC:
        raise NotMcapError(f"{source}: not an MCAP file (bad magic)")
    try:
        profile, _ = read_header(source)
    except TruncatedBagError:
        raise NothingToRecoverError(f"{source}: cut short inside its header") from None
    if profile != "ros2":
        raise WrongProfileError(f"{source}: MCAP profile is {profile!r}, not 'ros2'")
    report = RecoveryReport(source=source, output=output)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    for record in _scan(data, report):
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message):
            messages.append(record)
    report.bytes_lost = len(data) - report.bytes_read if not report.complete else 0
    usable = [m for m in messages if m.channel_id in channels
              and channels[m.channel_id].schema_id in schemas]
    if not usable:
        raise NothingToRecoverError(f"{source}: no finished chunk with messages to recover")
    with BagWriter(output, params) as writer:
        for cid in sorted(channels):
            ch = channels[cid]
            if ch.schema_id not in schemas:
                continue
            schema = schemas[ch.schema_id]
            writer.add_topic(ch.topic, schema.name, schema_data=schema.data.decode(),
                             metadata=dict(ch.metadata))
        for m in usable:
            topic = channels[m.channel_id].topic
            writer.write(topic, m.data, m.log_time, m.publish_time)
            report.topics[topic] = report.topics.get(topic, 0) + 1
    report.messages = len(usable)
    return report
