"""Published CMAC tile widths per task (metres, degrees), from the UT Austin keepaway players."""

from __future__ import annotations

PUBLISHED_TILE_WIDTHS: dict[str, tuple[float, ...]] = {
    "3v2": (2, 2, 3, 2, 3, 2, 3, 3, 3, 4, 4, 10, 10),
    "4v3": (2, 2, 2, 3, 3, 3, 3, 2, 2, 3, 3, 3, 3, 4, 4, 4, 10, 10, 10),
}


def default_tile_widths(task) -> tuple[float, ...]:
    """The published widths for 3v2/4v3; other sizes follow the 4v3 pattern per variable group."""
    name = f"{task.n_keepers}v{task.n_takers}"
    if name in PUBLISHED_TILE_WIDTHS:
        return tuple(float(w) for w in PUBLISHED_TILE_WIDTHS[name])
    n, m = task.n_keepers, task.n_takers
    last3 = lambda k: [2.0] * (k - 1) + [3.0]  # noqa: E731
    widths = [2.0] + last3(n - 1) + [3.0] * m + last3(n - 1) + [3.0] * m
    widths += [4.0] * (n - 1) + [10.0] * (n - 1)
    return tuple(widths)


def resolve_tile_widths(task, widths) -> tuple[float, ...]:
    """Check user widths (one positive width per state variable) or take the defaults."""
    if widths is None:
        return default_tile_widths(task)
    widths = tuple(float(w) for w in widths)
    if len(widths) != task.n_state_vars or min(widths) <= 0:
        raise ValueError(f"tile_widths needs {task.n_state_vars} positive widths for "
                         f"{task.n_keepers}v{task.n_takers}, got {widths}")
    return widths
