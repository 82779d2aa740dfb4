"""rosbag2's bag metadata (Jazzy, version 9): metadata.yaml and the MCAP `rosbag2` record.

The text is laid out the way rosbag2 writes it (yaml-cpp block style, rosbag2_storage/yaml.hpp's
key order): `metadata.yaml` holds it under `rosbag2_bagfile_information:`; the MCAP Metadata
record `rosbag2` holds the same mapping unindented under the key `serialized_metadata` (as
rosbag2_storage_mcap's update_metadata writes it when the bag is opened and when it is closed).
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from .errors import BagError
from .qos import QosProfile, parse_qos, qos_lines

VERSION = 9
FILE_NAME = "metadata.yaml"
RECORD_NAME = "rosbag2"
RECORD_KEY = "serialized_metadata"
NO_TIME = 9223372036854775807  # rosbag2's starting time before the first message (ns max)
_PLAIN = re.compile(r"^[A-Za-z0-9_/][A-Za-z0-9_/.\-]*$")
_SPECIAL = {"true", "false", "yes", "no", "on", "off", "null", "y", "n", "~"}


@dataclass
class TopicEntry:
    """One topic of the bag: name, type, QoS and message count."""

    name: str
    type: str  # pkg/msg/Type
    offered_qos: list[QosProfile] = field(default_factory=list)
    type_hash: str = ""
    message_count: int = 0
    serialization_format: str = "cdr"


@dataclass
class FileEntry:
    """One storage file of the bag (relative to the bag directory)."""

    path: str
    starting_time_ns: int = NO_TIME
    duration_ns: int = 0
    message_count: int = 0


@dataclass
class BagMetadata:
    """The fields of rosbag2's BagMetadata that a bag written here carries."""

    files: list[FileEntry]
    topics: list[TopicEntry] = field(default_factory=list)
    starting_time_ns: int = NO_TIME
    duration_ns: int = 0
    message_count: int = 0
    compression_format: str = ""
    compression_mode: str = ""
    custom_data: dict[str, str] = field(default_factory=dict)
    ros_distro: str = field(default_factory=lambda: os.environ.get("ROS_DISTRO") or "jazzy")
    storage_identifier: str = "mcap"
    version: int = VERSION

    @property
    def relative_file_paths(self) -> list[str]:
        return [f.path for f in self.files]


def scalar(value: str) -> str:
    """A string as yaml-cpp emits it: plain where unambiguous, else double-quoted."""
    if value == "":
        return '""'
    if _PLAIN.match(value) and value.lower() not in _SPECIAL and not _number(value):
        return value
    out = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    out = out.replace("\t", "\\t").replace("\r", "\\r")
    return f'"{out}"'


def _number(value: str) -> bool:
    try:
        float(value)
    except ValueError:
        return value.lower() in (".inf", "-.inf", ".nan")
    return True


def _seq(key: str, items: list[list[str]], indent: str) -> list[str]:
    """`key:` followed by a block sequence of mappings (each given as its lines)."""
    if not items:
        return [f"{indent}{key}: []"]
    out = [f"{indent}{key}:"]
    for lines in items:
        out.append(f"{indent}  - {lines[0]}")
        out += [f"{indent}    {line}" for line in lines[1:]]
    return out


def body_lines(md: BagMetadata) -> list[str]:
    """The BagMetadata mapping as block-style lines (no base indentation)."""
    topics = []
    for t in md.topics:
        qos = qos_lines(t.offered_qos)
        item = ["topic_metadata:", f"  name: {scalar(t.name)}", f"  type: {scalar(t.type)}",
                f"  serialization_format: {scalar(t.serialization_format)}"]
        item += (["  offered_qos_profiles:"] + [f"    {line}" for line in qos] if qos
                 else ["  offered_qos_profiles: []"])
        item += [f"  type_description_hash: {scalar(t.type_hash)}",
                 f"message_count: {int(t.message_count)}"]
        topics.append(item)
    files = [[f"path: {scalar(f.path)}", "starting_time:",
              f"  nanoseconds_since_epoch: {int(f.starting_time_ns)}", "duration:",
              f"  nanoseconds: {int(f.duration_ns)}", f"message_count: {int(f.message_count)}"]
             for f in md.files]
    lines = [f"version: {int(md.version)}", f"storage_identifier: {scalar(md.storage_identifier)}",
             "duration:", f"  nanoseconds: {int(md.duration_ns)}", "starting_time:",
             f"  nanoseconds_since_epoch: {int(md.starting_time_ns)}",
             f"message_count: {int(md.message_count)}"]
    lines += _seq("topics_with_message_count", topics, "")
    lines += [f"compression_format: {scalar(md.compression_format)}",
              f"compression_mode: {scalar(md.compression_mode)}"]
    paths = md.relative_file_paths
    lines += ["relative_file_paths:"] + [f"  - {scalar(p)}" for p in paths] if paths \
        else ["relative_file_paths: []"]
    lines += _seq("files", files, "")
    if md.custom_data:
        lines += ["custom_data:"] + [f"  {scalar(k)}: {scalar(v)}"
                                     for k, v in md.custom_data.items()]
    else:
        lines.append("custom_data: ~")
    lines.append(f"ros_distro: {scalar(md.ros_distro)}")
    return lines


def metadata_yaml(md: BagMetadata) -> str:
    """The text of metadata.yaml."""
    return "rosbag2_bagfile_information:\n" + "".join(f"  {line}\n" for line in body_lines(md))


def serialized_metadata(md: BagMetadata) -> str:
    """The value of `serialized_metadata` in the MCAP `rosbag2` record (YAML::Dump, no newline)."""
    return "\n".join(body_lines(md))


def write_atomic(path: Path, text: str) -> None:
    """Write a small text file via a temporary name and rename; no temporary is left on failure."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with open(tmp, "w") as f:
            f.write(text)
            f.flush()
        os.replace(tmp, path)
    except BaseException:
        try:
            tmp.unlink()
        except OSError:
            pass
        raise


def read_metadata(directory: Path) -> BagMetadata:
    """Parse a bag directory's metadata.yaml (any version rosbag2 writes); one-line BagError."""
    import yaml
    path = directory / FILE_NAME
    try:
        doc = yaml.safe_load(path.read_text())
        info = doc["rosbag2_bagfile_information"]
        files = [str(p) for p in info["relative_file_paths"]]
        storage = str(info.get("storage_identifier", ""))
    except (OSError, UnicodeDecodeError) as exc:
        raise BagError(f"{path}: cannot read ({exc.strerror or exc})") from None
    except (yaml.YAMLError, TypeError, KeyError) as exc:
        what = type(exc).__name__ if not isinstance(exc, KeyError) else f"no key {exc}"
        raise BagError(f"{path}: not rosbag2 metadata ({what}); `recover` the bag directory "
                       "to write a new one") from None
    if storage != "mcap":
        raise BagError(f"{path}: storage {storage or 'unknown'!r} is not supported (only mcap); "
                       f"convert it with rosbags-convert")
    topics = []
    for entry in info.get("topics_with_message_count") or []:
        try:
            t = entry["topic_metadata"]
            qos = t.get("offered_qos_profiles") or []
            topics.append(TopicEntry(str(t["name"]), str(t["type"]),
                                     parse_qos(qos if isinstance(qos, str)
                                               else yaml.safe_dump(qos)),
                                     str(t.get("type_description_hash") or ""),
                                     int(entry.get("message_count", 0)),
                                     str(t.get("serialization_format", "cdr"))))
        except (TypeError, KeyError, ValueError):
            continue
    return BagMetadata(files=[FileEntry(p) for p in files], topics=topics,
                       message_count=int(info.get("message_count") or 0),
                       ros_distro=str(info.get("ros_distro") or ""),
                       version=int(info.get("version") or 0))
