"""Walk the top-level records of an MCAP file, checking each one; resynchronise after damage.

A record is opcode (1 byte), length (8 bytes), body. A chunk is good when it parses, decompresses
and matches its CRC. After a bad record the walk continues at the record's end if its length
leads to a plausible record header, else at the next offset where a well-formed record starts
(the summary's chunk offsets first, where known). Used by `recover` (tolerant: report and skip)
and by the reader for files without a summary (strict: the first damage is an error).
"""
from __future__ import annotations

import io
import re
import struct
from dataclasses import dataclass
from typing import Any, Iterable, Iterator

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Footer, Message, Metadata, Schema
from mcap.stream_reader import breakup_chunk

MAGIC = b"\x89MCAP0\r\n"
KNOWN = frozenset(int(o) for o in Opcode)
_CANDIDATE = re.compile(b"[\x02-\x0f]")  # opcodes a resynchronised walk can land on
MAX_RECORD = 1 << 34  # lengths beyond this are damage, not data


@dataclass(frozen=True)
class Damage:
    """A stretch of the file that could not be used."""

    start: int
    end: int
    what: str
    chunk: int | None = None  # 1-based number of the damaged chunk, where it is one


@dataclass(frozen=True)
class ChunkContent:
    """The records of one good chunk."""

    number: int  # 1-based, in file order
    offset: int
    records: list


def describe(exc: BaseException) -> str:
    """A short reason for a record that failed to parse or check."""
    name = type(exc).__name__
    if name == "ZstdError":
        return f"zstd: {exc}"
    if name == "CRCValidationError":
        return "CRC mismatch"
    text = str(exc).splitlines()[0] if str(exc) else ""
    return f"{name}: {text}" if text else name


def read_chunk(body: bytes | memoryview) -> list:
    """A chunk record's body -> its records (schemas, channels, messages), CRC checked."""
    chunk = Chunk.read(ReadDataStream(io.BytesIO(body)))
    return breakup_chunk(chunk, validate_crc=True)


def header_at(data: bytes | memoryview, pos: int) -> tuple[int, int] | None:
    """(opcode, end) of a plausible record header at pos, else None."""
    n = len(data)
    if pos + 9 > n or data[pos] not in KNOWN:
        return None
    (length,) = struct.unpack_from("<Q", data, pos + 1)
    end = pos + 9 + length
    if length > MAX_RECORD or end > n:
        return None
    return data[pos], end


def _followed_well(data, end: int) -> bool:
    """The bytes at `end` are the end of the file, the closing magic or another record."""
    n = len(data)
    return end == n or bytes(data[end:end + 8]) == MAGIC or header_at(data, end) is not None


def _parse(opcode: int, body, length: int) -> Any:
    stream = ReadDataStream(io.BytesIO(body))
    if opcode == Opcode.SCHEMA:
        return Schema.read(stream)
    if opcode == Opcode.CHANNEL:
        return Channel.read(stream)
    if opcode == Opcode.MESSAGE:
        return Message.read(stream, length)
    if opcode == Opcode.METADATA:
        return Metadata.read(stream)
    if opcode == Opcode.FOOTER:
        return Footer.read(stream)
    return None  # indexes, statistics, attachments, ...: not needed to rebuild a bag


def walk(data: bytes | memoryview, start: int, tolerant: bool = True,
         hints: Iterable[int] = ()) -> Iterator[Any]:
    """Yield Schema, Channel, Message, Metadata, ChunkContent, Damage and Footer records.

    Strict (`tolerant=False`): the first Damage is yielded and the walk ends. `hints` are
    offsets where records are known to start (the summary's chunk offsets).
    """
    n = len(data)
    hints = sorted(set(int(h) for h in hints))
    pos, chunks, in_summary = start, 0, False
    while pos < n:
        if n - pos == 8 and bytes(data[pos:]) == MAGIC:
            return
        head = header_at(data, pos)
        if head is None:
            if pos + 9 > n:
                yield Damage(pos, n, "cut short")
                return
            nxt = _resync(data, pos + 1, hints)
            if nxt >= n and data[pos] in KNOWN:
                yield Damage(pos, n, "cut short inside a record")
                return
            if data[pos] == Opcode.CHUNK:
                chunks += 1
                yield Damage(pos, nxt, f"chunk {chunks} damaged (record length)", chunks)
            else:
                yield Damage(pos, nxt, "not a record (damaged bytes)")
            if not tolerant or nxt >= n:
                return
            pos = nxt
            continue
        opcode, end = head
        length = end - pos - 9
        body = memoryview(data)[pos + 9:end]
        item: Any = None
        try:
            if opcode == Opcode.CHUNK:
                chunks += 1
                item = ChunkContent(chunks, pos, read_chunk(body))
            elif not in_summary or opcode in (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.FOOTER):
                item = _parse(opcode, body, length)
        except Exception as exc:  # any parse/decompress/CRC failure is damage  # noqa: BLE001
            plausible = _followed_well(data, end)
            nxt = end if plausible else _resync(data, pos + 1, hints)
            what = (f"chunk {chunks} damaged ({describe(exc)})" if opcode == Opcode.CHUNK
                    else f"damaged {Opcode(opcode).name.lower()} record ({describe(exc)})")
            yield Damage(pos, nxt, what, chunks if opcode == Opcode.CHUNK else None)
            if not tolerant or nxt >= n:
                return
            pos = nxt
            continue
        if opcode == Opcode.DATA_END:
            in_summary = True
        if item is not None:
            yield item
        if opcode == Opcode.FOOTER:
            return
        pos = end


def _resync(data, pos: int, hints: list[int]) -> int:
    """The first offset >= pos where a well-formed record starts (len(data) if none)."""
    n = len(data)
    hinted = next((h for h in hints if h >= pos and header_at(data, h)), None)
    view = bytes(data[pos:hinted if hinted is not None else n])
    for match in _CANDIDATE.finditer(view):
        p = pos + match.start()
        head = header_at(data, p)
        if head is None or not _followed_well(data, head[1]):
            continue
        opcode, end = head
        if opcode == Opcode.CHUNK:
            try:
                read_chunk(memoryview(data)[p + 9:end])
            except Exception:  # noqa: BLE001
                continue
        return p
    return hinted if hinted is not None else n
