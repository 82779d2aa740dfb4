"""Versioned, pickle-free checkpoint files: one npz holding the arrays and a JSON header.

The header (array `__meta__`, UTF-8 JSON) carries the format name, version, representation name,
its parameters, the task, free-form JSON state and a SHA-256 digest of every array and of the
rest of the header, so a file that is truncated, altered (weights, or the header: relabelled to
another representation or task) or from another version is rejected with a `CheckpointError`.
Version 2 put the header inside the digest; version 1 files (header outside) are refused.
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

from keepaway_sim.outputs import atomic_write_bytes

FORMAT = "keepaway-representation"
VERSION = 2
_META = "__meta__"


class CheckpointError(ValueError):
    """A checkpoint file that cannot be used (unreadable, corrupted, wrong format or version)."""


def _digest(arrays: dict[str, np.ndarray], header: dict[str, Any] | None = None) -> str:
    """SHA-256 over every array (name, dtype, shape, bytes) and the header without its digest."""
    h = hashlib.sha256()
    for key in sorted(arrays):
        a = np.ascontiguousarray(arrays[key])
        h.update(key.encode())
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    rest = {k: v for k, v in (header or {}).items() if k != "digest"}
    h.update(json.dumps(rest, sort_keys=True, allow_nan=False).encode())
    return h.hexdigest()


def write_checkpoint(path: str | os.PathLike, header: dict[str, Any],
                     arrays: dict[str, np.ndarray]) -> Path:
    """Write `arrays` and the JSON `header` atomically to `path` (npz, compressed)."""
    if _META in arrays:
        raise ValueError(f"array name {_META!r} is reserved")
    meta = {"format": FORMAT, "version": VERSION, **header}
    meta["digest"] = _digest(arrays, meta)
    blob = np.frombuffer(json.dumps(meta, sort_keys=True, allow_nan=False).encode(),
                         dtype=np.uint8)
    buf = io.BytesIO()
    np.savez_compressed(buf, **{_META: blob}, **arrays)
    return atomic_write_bytes(path, buf.getvalue())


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
    if not isinstance(meta, dict):
        raise CheckpointError(f"{path}: checkpoint header is a JSON {type(meta).__name__}, "
                              f"expected an object")
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: format {meta.get('format')!r} is not {FORMAT!r}")
    if meta.get("version") != VERSION:
        raise CheckpointError(f"{path}: checkpoint version {meta.get('version')!r} is not "
                              f"supported (this build reads version {VERSION})")
    try:
        digest = _digest(arrays, meta)
    except ValueError as e:  # NaN/Infinity in the header: never written by write_checkpoint
        raise CheckpointError(f"{path}: corrupted checkpoint header ({e})") from e
    if meta.get("digest") != digest:
        raise CheckpointError(f"{path}: corrupted or altered checkpoint (digest mismatch: the "
                              f"arrays or the header changed after it was written)")
    return meta, arrays
