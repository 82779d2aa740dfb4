"""Keep numba's on-disk kernel cache consistent with the sources of this package.

numba's ``cache=True`` validates an entry only against the timestamp of the file defining the
function, not of the files whose kernels it inlines (step_world in cycle.py embeds skills.py),
and a process still running older code may write entries at any time. So the package's kernels
are cached in a directory named after a hash of the module sources they can depend on: every
module that imports numba and every package module those import, directly or not (found by
reading the import statements). A changed kernel source means a fresh directory, and stale
entries can never be loaded; a change to a module no kernel reaches (game.py, env.py,
curve_stats.py, ...) keeps the compiled kernels. Old directories are pruned after a day.
"""

from __future__ import annotations

import ast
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


def _imports(tree: ast.Module, modules: set[str]) -> tuple[bool, set[str]]:
    """(imports numba itself, package modules imported) of one module's syntax tree."""
    numba, deps = False, set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                numba |= a.name == "numba"
                if parts[0] == _PKG.name:
                    deps.add(parts[1] if len(parts) > 1 else "__init__")
        elif isinstance(node, ast.ImportFrom):
            parts = (node.module or "").split(".")
            numba |= node.level == 0 and node.module == "numba"
            if node.level == 0 and parts[0] != _PKG.name:
                continue
            sub = parts[1:] if node.level == 0 else [p for p in parts if p]
            if node.level > 1:
                deps.add("__init__")  # outside the package: be safe
            elif sub:
                deps.add(sub[0])
            else:  # from keepaway_sim import x: a module, or a name from __init__
                deps.update(a.name if a.name in modules else "__init__" for a in node.names)
    return numba, deps


def kernel_sources(pkg: Path = _PKG) -> list[Path]:
    """The package modules the kernels can depend on (module docstring), sorted; all of them
    if a module cannot be parsed."""
    paths = {p.stem: p for p in pkg.glob("*.py")}
    try:
        parsed = {name: _imports(ast.parse(p.read_bytes()), set(paths))
                  for name, p in paths.items()}
    except (SyntaxError, ValueError):
        return sorted(paths.values())
    todo = [name for name, (numba, _) in parsed.items() if numba]
    seen = set(todo)
    while todo:
        for dep in parsed[todo.pop()][1]:
            if dep in paths and dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return sorted(paths[name] for name in seen)


def source_hash(pkg: Path = _PKG) -> str:
    """sha256 over the sources of kernel_sources(pkg) (sorted by name)."""
    h = hashlib.sha256()
    for path in kernel_sources(pkg):
        h.update(str(path.relative_to(pkg)).encode())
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
            if game.step().done:  # an episode can end within 20 cycles
                game.reset()
        for parallel in (False, True):
            BatchedGames(n_games=2, behaviour=behaviour, parallel=parallel).run("hand_coded", 20)


def main() -> None:
    """`python -c 'from keepaway_sim.kernel_cache import main; main()'` (the package imports
    this module, so `python -m` would run it twice)."""
    started = time.monotonic()
    warm()
    print(f"kernel_cache: kernels ready in {cache_dir()} ({time.monotonic() - started:.1f} s)")
