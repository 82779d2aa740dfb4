"""Salvage every intact chunk of damaged or unfinished bags into a new, finished bag.

Each MCAP file is walked record by record (transfer_tools.bag.scan): a chunk that fails to
decompress or its CRC is skipped and reported; after bytes that are no record at all the walk
resumes at the next well-formed record (at the summary's chunk offsets first, where the file has
a summary). Schemas, channels (with their metadata) and the messages of every good chunk go to
the output, written under a temporary name and renamed when complete; an existing output is
never replaced unless `force`. A bag directory's output is a bag directory with a new
metadata.yaml.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from mcap.reader import SeekingReader
from mcap.records import Channel, Footer, Message, Schema

from .errors import BagError, BagNotFoundError, NothingToRecoverError, NotMcapError
from .layout import find_bag
from .reader import MAGIC, read_header
from .scan import ChunkContent, Damage, walk
from .writer import BagWriter, WriterParams


@dataclass
class RecoveryReport:
    """What `recover` salvaged and what it skipped."""

    source: Path
    output: Path
    messages: int = 0
    chunks: int = 0  # good chunks
    complete: bool = False  # every source file was finished and undamaged
    skipped: list[tuple[Path, Damage]] = field(default_factory=list)
    orphans: int = 0  # messages whose channel or schema is lost
    topics: dict[str, int] = field(default_factory=dict)

    def summary(self) -> str:
        """One line for the CLI."""
        cut = [d for _, d in self.skipped if d.what.startswith("cut short")]
        damaged = len(self.skipped) - len(cut)
        parts = ["was complete"] if self.complete else []
        if damaged:
            parts.append(f"skipped {damaged} damaged part(s)")
        if cut:
            parts.append(f"cut short: {sum(d.end - d.start for d in cut)} trailing bytes lost")
        if self.orphans:
            parts.append(f"{self.orphans} messages without channel dropped")
        return (f"recovered {self.messages} messages in {self.chunks} chunks from {self.source} "
                f"({', '.join(parts) or 'was unfinished'}) -> {self.output}")

    def skipped_lines(self) -> list[str]:
        """One line per skipped part: file, byte range, what."""
        return [f"skipped {p.name} bytes {d.start}..{d.end}: {d.what}" for p, d in self.skipped]


def default_output(source: Path) -> Path:
    """`run.mcap` -> `run.recovered.mcap`; bag directory `run` -> `run.recovered`."""
    if source.is_dir():
        return source.with_name(source.name + ".recovered")
    return source.with_name(source.stem + ".recovered.mcap")


def source_files(source: Path) -> list[Path]:
    """The MCAP files of a bag to recover (a damaged metadata.yaml is no obstacle)."""
    if not source.exists():
        raise BagNotFoundError(f"{source}: no such bag file")
    if not source.is_dir():
        return [source]
    try:
        return list(find_bag(source).files)
    except BagError:
        files = sorted(p for p in source.glob("*.mcap") if p.is_file())
        if not files:
            raise NotMcapError(f"{source}: is a directory without .mcap files, not a bag") \
                from None
        return files


def _summary_hints(path: Path) -> tuple[list[int], dict[int, Schema], dict[int, Channel]]:
    """Chunk offsets, schemas and channels from the summary, if it is readable."""
    try:
        with open(path, "rb") as f:
            summary = SeekingReader(f, validate_crcs=True).get_summary()
    except Exception:  # noqa: BLE001  (damaged or no summary: the walk finds the chunks)
        return [], {}, {}
    if summary is None:
        return [], {}, {}
    return ([c.chunk_start_offset for c in summary.chunk_indexes], dict(summary.schemas),
            dict(summary.channels))


def _salvage(path: Path, report: RecoveryReport):
    """(schemas, channels, messages) of one file; damage goes to the report."""
    data = path.read_bytes()
    if data[:8] != MAGIC:
        raise NotMcapError(f"{path}: not an MCAP file (bad magic)")
    try:
        profile, _ = read_header(path)
    except BagError:
        raise NothingToRecoverError(f"{path}: cut short or damaged inside its header") from None
    if profile != "ros2":
        raise NotMcapError(f"{path}: MCAP profile is {profile!r}, not 'ros2'")
    hints, schemas, channels = _summary_hints(path)
    messages: list[Message] = []
    finished = False
    for item in walk(data, len(MAGIC), tolerant=True, hints=hints):
        if isinstance(item, Damage):
            report.skipped.append((path, item))
            continue
        records = item.records if isinstance(item, ChunkContent) else [item]
        if isinstance(item, ChunkContent):
            report.chunks += 1
        for r in records:
            if isinstance(r, Schema):
                schemas.setdefault(r.id, r)
            elif isinstance(r, Channel):
                channels.setdefault(r.id, r)
            elif isinstance(r, Message):
                messages.append(r)
        if isinstance(item, Footer):
            finished = True
    return schemas, channels, messages, finished


def recover(source: str | os.PathLike, output: str | os.PathLike | None = None,
            params: WriterParams | None = None, force: bool = False) -> RecoveryReport:
    """Write the intact chunks of `source` to `output` (default beside it, see default_output)."""
    source = Path(source)
    files = source_files(source)
    output = Path(output) if output is not None else default_output(source)
    same = output.resolve() == source.resolve() or any(
        output.resolve() == f.resolve() for f in files)
    if same:
        raise NotMcapError(f"{source}: recovery output must differ from the source")
    if (output.exists() or output.is_symlink()) and not force:
        raise BagError(f"{output}: already exists (not replaced; use --force to replace it)")
    report = RecoveryReport(source=source, output=output)
    topics: dict[str, tuple[Schema, Channel]] = {}
    stream: list[tuple[int, int, str, Message]] = []
    all_finished = True
    for path in files:
        schemas, channels, messages, finished = _salvage(path, report)
        all_finished &= finished
        for ch in channels.values():
            if ch.schema_id in schemas:
                topics.setdefault(ch.topic, (schemas[ch.schema_id], ch))
        for m in messages:
            ch = channels.get(m.channel_id)
            if ch is None or ch.schema_id not in schemas:
                report.orphans += 1
                continue
            stream.append((m.log_time, len(stream), ch.topic, m))
    report.complete = all_finished and not report.skipped and not report.orphans
    if not stream:
        skipped = "; ".join(report.skipped_lines()[:3]) or "no chunk with messages"
        raise NothingToRecoverError(f"{source}: nothing to recover ({skipped})")
    stream.sort(key=lambda s: (s[0], s[1]))
    with BagWriter(output, params, atomic=True, overwrite=force) as writer:
        for topic, (schema, ch) in topics.items():
            writer.add_topic(topic, schema.name, schema_data=schema.data.decode(errors="replace"),
                             metadata=dict(ch.metadata))
        for _, _, topic, m in stream:
            writer.write(topic, m.data, m.log_time, m.publish_time)
            report.topics[topic] = report.topics.get(topic, 0) + 1
    report.messages = len(stream)
    return report
