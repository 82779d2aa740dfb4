"""Where a bag's files are: a rosbag2 bag directory (metadata.yaml + .mcap files) or a bare .mcap.

Reading: a directory's metadata.yaml lists its files; without one, the directory's .mcap files
are read in name order (a recorder killed before writing it, or a copied bag). Writing: a path
ending in `.mcap` is a bare file; any other path is a bag directory holding `<name>_0.mcap`,
the name `ros2 bag record -o <name>` gives.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .errors import BagError, BagNotFoundError, NotMcapError
from .metadata import FILE_NAME, BagMetadata, read_metadata


@dataclass(frozen=True)
class BagPaths:
    """A bag as found on disk."""

    path: Path  # what was named
    directory: Path | None  # the bag directory, None for a bare .mcap
    files: tuple[Path, ...]  # its MCAP files, in order
    metadata: BagMetadata | None  # the parsed metadata.yaml, None if there is none


def is_bag_dir_name(path: Path) -> bool:
    """Output paths not ending in .mcap name a bag directory."""
    return path.suffix != ".mcap"


def find_bag(path: str | os.PathLike) -> BagPaths:
    """Resolve a bag path given by a user; one-line BagError if it is not a bag."""
    path = Path(path)
    if not path.exists():
        raise BagNotFoundError(f"{path}: no such bag file")
    if not path.is_dir():
        return BagPaths(path, None, (path,), None)
    meta_file = path / FILE_NAME
    if meta_file.exists():
        md = read_metadata(path)
        files = tuple(path / f for f in md.relative_file_paths)
        missing = [str(f.name) for f in files if not f.is_file()]
        if missing:
            raise BagError(f"{meta_file}: lists {', '.join(missing)}, not in {path}")
        if not files:
            raise BagError(f"{meta_file}: lists no storage files")
        return BagPaths(path, path, files, md)
    files = tuple(sorted(p for p in path.glob("*.mcap") if p.is_file()))
    if not files:
        raise NotMcapError(f"{path}: is a directory without {FILE_NAME} or .mcap files, "
                           "not a bag")
    return BagPaths(path, path, files, None)


def output_files(path: Path, with_metadata: bool | None = None) -> tuple[Path, Path | None]:
    """(mcap file, metadata.yaml or None) that writing a bag to `path` creates.

    `with_metadata` None: a bag directory gets metadata.yaml, a bare .mcap none; True with a
    .mcap path puts metadata.yaml beside the file (its folder becomes the bag directory).
    """
    if is_bag_dir_name(path):
        return path / f"{path.name}_0.mcap", path / FILE_NAME
    if with_metadata:
        return path, path.parent / FILE_NAME
    return path, None
