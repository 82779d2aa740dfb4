"""Keep numba's on-disk kernel cache consistent with the sources of this package.

numba's ``cache=True`` validates an entry only against the timestamp of the file defining the
function, not of the files whose kernels it inlines (step_world in cycle.py embeds skills.py),
and a process still running older code may write entries at any time. So the package's kernels
are cached in a directory named after a hash of all its module sources: a changed source means
a fresh directory, and stale entries can never be loaded. Old directories are pruned after a day.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import time
from collections.abc import Iterator
from pathlib import Path

_PKG = Path(__file__).resolve().parent
_PREFIX = "keepaway_sim-"
_PRUNE_AFTER_S = 86400.0


def source_hash() -> str:
    """sha256 over the package's module sources (sorted by name)."""
    h = hashlib.sha256()
    for path in sorted(_PKG.glob("*.py")):
        h.update(str(path.relative_to(_PKG)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def cache_dir() -> Path:
    """Kernel cache directory for the current sources (under NUMBA_CACHE_DIR if set)."""
    base = os.environ.get("NUMBA_CACHE_DIR") or str(_PKG / "__pycache__" / "numba")
    return Path(base) / f"{_PREFIX}{source_hash()[:16]}"


def _prune(current: Path) -> None:
    now = time.time()
    try:
        for d in current.parent.glob(f"{_PREFIX}*"):
            if d != current and now - d.stat().st_mtime > _PRUNE_AFTER_S:
                shutil.rmtree(d, ignore_errors=True)
    except OSError:
        pass


@contextlib.contextmanager
def kernel_cache() -> Iterator[Path]:
    """While active, ``@njit(cache=True)`` functions being defined cache into cache_dir()."""
    from numba.core import config

    path = cache_dir()
    try:
        path.mkdir(parents=True, exist_ok=True)
        os.utime(path)
        _prune(path)
    except OSError:
        pass  # not writable: numba falls back to its default locations
    saved = config.CACHE_DIR
    config.CACHE_DIR = str(path)
    try:
        yield path
    finally:
        config.CACHE_DIR = saved


def warm() -> None:
    """Compile every kernel into the cache (per-cycle game, serial and parallel batched runs,
    each perception mode), so processes started afterwards (test workers, nodes) only load it."""
    from keepaway_sim.batched import BatchedGames
    from keepaway_sim.game import KeepawayGame
    from keepaway_sim.params import KeepawayParams

    for perception in ("full", "server"):
        behaviour = KeepawayParams(perception=perception)
        game = KeepawayGame(behaviour=behaviour)
        for _ in range(20):
            game.step()
        for parallel in (False, True):
            BatchedGames(n_games=2, behaviour=behaviour, parallel=parallel).run("hand_coded", 20)


def main() -> None:
    """`python -c 'from keepaway_sim.kernel_cache import main; main()'` (the package imports
    this module, so `python -m` would run it twice)."""
    started = time.monotonic()
    warm()
    print(f"kernel_cache: kernels ready in {cache_dir()} ({time.monotonic() - started:.1f} s)")
