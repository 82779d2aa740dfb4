"""Versioned, pickle-free checkpoint files: one npz holding the arrays and a JSON header.

The header (array `__meta__`, UTF-8 JSON) carries the format name, version, representation name,
its parameters, the task, free-form JSON state and a SHA-256 digest of every array, so a file
that is truncated, altered or from another version is rejected with a `CheckpointError`.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

FORMAT = "keepaway-representation"
VERSION = 1
_META = "__meta__"


class CheckpointError(ValueError):
    """A checkpoint file that cannot be used (unreadable, corrupted, wrong format or version)."""


def _digest(arrays: dict[str, np.ndarray]) -> str:
    h = hashlib.sha256()
    for key in sorted(arrays):
        a = np.ascontiguousarray(arrays[key])
        h.update(key.encode())
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def write_checkpoint(path: str | os.PathLike, header: dict[str, Any],
                     arrays: dict[str, np.ndarray]) -> Path:
    """Write `arrays` and the JSON `header` atomically to `path` (npz, compressed)."""
    if _META in arrays:
        raise ValueError(f"array name {_META!r} is reserved")
    meta = {"format": FORMAT, "version": VERSION, **header, "digest": _digest(arrays)}
    blob = np.frombuffer(json.dumps(meta, sort_keys=True).encode(), dtype=np.uint8)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    np.savez_compressed(buf, **{_META: blob}, **arrays)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(buf.getvalue())
    os.replace(tmp, path)
    return path


def read_checkpoint(path: str | os.PathLike) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Read a checkpoint: (header, arrays); raises CheckpointError saying what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no such checkpoint file")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as e:
        raise CheckpointError(f"{path}: corrupted or not a keepaway checkpoint ({e})") from e
    if _META not in arrays:
        raise CheckpointError(f"{path}: not a keepaway checkpoint (no {_META} header)")
    try:
        meta = json.loads(arrays.pop(_META).tobytes().decode())
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise CheckpointError(f"{path}: corrupted checkpoint header ({e})") from e
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: format {meta.get('format')!r} is not {FORMAT!r}")
    if meta.get("version") != VERSION:
        raise CheckpointError(f"{path}: checkpoint version {meta.get('version')!r} is not "
                              f"supported (this build reads version {VERSION})")
    if meta.get("digest") != _digest(arrays):
        raise CheckpointError(f"{path}: corrupted checkpoint (array digest mismatch)")
    return meta, arrays
