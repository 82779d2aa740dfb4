"""Where tools write: never over an input, never over an earlier result unless asked, never
outside the chosen folder, and through a temporary name in the same folder renamed into place.

Every CLI that writes files checks its outputs with `check_output_file` / `check_output_dir`
before doing any work, names files inside an output folder with `child`, and writes them with
`atomic_path` / `atomic_write_text`, so a crash or an error leaves either the old file or the
new one, and no `.tmp` behind.
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path


class OutputError(ValueError):
    """An output that would destroy an input or an earlier result, or cannot be written."""


_SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


def _real(path: str | os.PathLike) -> Path:
    return Path(os.path.realpath(os.path.abspath(os.fspath(path))))


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


def check_not_input(out: str | os.PathLike, inputs: Iterable[str | os.PathLike | None],
                    option: str = "--out", folder: bool = False) -> None:
    """OutputError if `out` is an input, lies inside an input folder, or (for an output
    `folder`) contains an input: writing it would destroy what is read."""
    o = _real(out)
    for given in inputs:
        if not given:
            continue
        i = _real(given)
        if _inside(o, i) or (folder and _inside(i, o)):
            raise OutputError(f"{option} {out}: is or overlaps the input {given}; "
                              f"choose another output")


def check_output_file(out: str | os.PathLike, inputs: Iterable = (), force: bool = False,
                      option: str = "--out", folder_ok: bool = False) -> Path:
    """A file (or, if `folder_ok`, a file or folder such as a bag) about to be written: not an
    input, its folder not a file, and not existing unless `force`; OutputError otherwise."""
    path = Path(out)
    if not os.fspath(out):
        raise OutputError(f"{option}: empty path")
    check_not_input(path, inputs, option, folder=folder_ok)
    if path.is_dir() and not folder_ok:
        raise OutputError(f"{option} {out}: is a directory, expected a file")
    if path.exists() and not force:
        raise OutputError(f"{option} {out}: already exists; pass --force to overwrite it")
    _check_parent(path, option, out)
    return path


def check_output_dir(out: str | os.PathLike, inputs: Iterable = (), force: bool = False,
                     option: str = "--out", resume: bool = False) -> Path:
    """A folder about to receive results: not a file, not overlapping an input, and (unless
    `force` or `resume`, where continuing is the meaning) empty or absent."""
    path = Path(out)
    if not os.fspath(out):
        raise OutputError(f"{option}: empty path")
    check_not_input(path, inputs, option, folder=True)
    if path.exists() and not path.is_dir():
        raise OutputError(f"{option} {out}: is a file, expected a directory")
    if path.is_dir() and any(path.iterdir()) and not (force or resume):
        raise OutputError(f"{option} {out}: already holds results; pass --force to overwrite "
                          f"them or choose another folder")
    _check_parent(path, option, out)
    return path


def _check_parent(path: Path, option: str, out) -> None:
    for parent in path.absolute().parents:
        if parent.exists():
            if not parent.is_dir():
                raise OutputError(f"{option} {out}: {parent} is a file, not a directory")
            if not os.access(parent, os.W_OK | os.X_OK):
                raise OutputError(f"{option} {out}: {parent} is not writable")
            return


def safe_name(name: str, where: str = "name") -> str:
    """A name usable as one file name: letters, digits, `_`, `-`, `.`, no separators, no `..`."""
    if not isinstance(name, str) or not _SAFE_NAME.match(name) or ".." in name:
        raise OutputError(f"{where}: {name!r} is not a plain file name (letters, digits, _ - . "
                          f"only; no '/', no '..')")
    return name


def child(folder: str | os.PathLike, *parts: str) -> Path:
    """folder/part/...; OutputError if the result would leave `folder` (absolute parts, `..`,
    or a symlink pointing out)."""
    base = Path(folder)
    path = base.joinpath(*parts)
    if any(Path(p).is_absolute() for p in parts) or not _inside(_real(path), _real(base)):
        raise OutputError(f"{path}: leaves the output folder {folder}")
    return path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a fresh temporary path beside `path` (not created: the caller writes a file or a
    folder there); on success rename it over `path`, on any error (or interrupt) remove it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # the suffix is kept at the end: writers that pick a format by extension (PNG, GIF) work
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".tmp{path.suffix}",
                                    dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    tmp.unlink()  # the name is reserved by its random part; writers create it themselves
    try:
        yield tmp
        if tmp.is_dir() and path.is_dir():
            import shutil
            shutil.rmtree(path)
        os.replace(tmp, path)
    except BaseException:
        if tmp.is_dir() and not tmp.is_symlink():
            import shutil
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.unlink(missing_ok=True)
        raise


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write bytes to a temporary file beside `path`, fsync, then rename it over `path`."""
    with atomic_path(path) as tmp:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # mode & ~umask
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
    return Path(path)


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write text atomically (see atomic_write_bytes)."""
    return atomic_write_bytes(path, text.encode())
