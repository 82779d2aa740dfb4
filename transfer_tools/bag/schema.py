"""ros2msg schema text (rosbag2 MCAP convention) and type hashes from the installed .msg files.

The schema of `pkg/msg/Type` is the type's .msg text followed, for every nested non-builtin type
(depth first, each once), by a line of 80 `=`, a line `MSG: pkg/Type` and that type's .msg text.
"""
from __future__ import annotations

import functools
import json
import os
import re
import sys
from pathlib import Path

from .errors import UnknownTypeError

SEPARATOR = "=" * 80
PRIMITIVES = frozenset(
    "bool byte char float32 float64 int8 uint8 int16 uint16 int32 uint32 int64 uint64 "
    "string wstring".split()
)
_FIELD = re.compile(r"^\s*([A-Za-z][\w/]*)(?:<=\d+)?(?:\[[^\]]*\])?\s+\w+")


def split_type_name(type_name: str) -> tuple[str, str]:
    """`pkg/msg/Type` or `pkg/Type` -> (pkg, Type); anything else is rejected."""
    parts = type_name.split("/")
    if len(parts) == 3 and parts[1] == "msg":
        return parts[0], parts[2]
    if len(parts) == 2:
        return parts[0], parts[1]
    raise UnknownTypeError(f"bad message type name {type_name!r}: expected pkg/msg/Type")


def share_dir(package: str) -> Path:
    """The share directory of an installed package (ament index, then `<sys.prefix>/share`)."""
    candidates = []
    if os.environ.get("AMENT_PREFIX_PATH"):
        try:
            from ament_index_python.packages import get_package_share_directory
            candidates.append(Path(get_package_share_directory(package)))
        except (LookupError, OSError, ValueError):
            pass
    candidates.append(Path(sys.prefix) / "share" / package)
    for path in candidates:
        if path.is_dir():
            return path
    raise UnknownTypeError(f"message package {package!r} is not installed (no share/{package})")


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The installed .msg text of `pkg/msg/Type`."""
    pkg, name = split_type_name(type_name)
    path = share_dir(pkg) / "msg" / f"{name}.msg"
    if not path.is_file():
        raise UnknownTypeError(f"message type {pkg}/msg/{name} is not installed ({path} missing)")
    return path.read_text()


def nested_types(pkg: str, text: str) -> list[str]:
    """Non-builtin field types of a .msg text as `pkg/Type`, in field order (no constants)."""
    found = []
    for line in text.splitlines():
        line = line.split("#", 1)[0]
        match = _FIELD.match(line)
        if not match or "=" in line:
            continue
        base = match.group(1)
        full = base if "/" in base else f"{pkg}/{base}"
        if base not in PRIMITIVES and full not in found:
            found.append(full)
    return found


@functools.lru_cache(maxsize=None)
def schema_text(type_name: str) -> str:
    """The full ros2msg schema of `pkg/msg/Type`, nested definitions included."""
    pkg, name = split_type_name(type_name)
    main = msg_text(f"{pkg}/msg/{name}")
    parts, seen = [main.rstrip("\n")], set()

    def visit(owner_pkg: str, text: str) -> None:
        for nested in nested_types(owner_pkg, text):
            if nested in seen:
                continue
            seen.add(nested)
            npkg, nname = split_type_name(nested)
            ntext = msg_text(f"{npkg}/msg/{nname}")
            parts.append(f"{SEPARATOR}\nMSG: {npkg}/{nname}\n{ntext.rstrip(chr(10))}")
            visit(npkg, ntext)

    visit(pkg, main)
    return "\n".join(parts) + "\n"


@functools.lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """The RIHS01 type hash from the installed type description JSON, or "" if there is none."""
    pkg, name = split_type_name(type_name)
    try:
        path = share_dir(pkg) / "msg" / f"{name}.json"
        hashes = json.loads(path.read_text())["type_hashes"]
    except (UnknownTypeError, OSError, ValueError, KeyError):
        return ""
    wanted = f"{pkg}/msg/{name}"
    return next((h["hash_string"] for h in hashes if h.get("type_name") == wanted), "")


def full_type_name(type_name: str) -> str:
    """Normalise `pkg/Type` or `pkg/msg/Type` to `pkg/msg/Type`."""
    pkg, name = split_type_name(type_name)
    return f"{pkg}/msg/{name}"
