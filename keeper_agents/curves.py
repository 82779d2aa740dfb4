"""Learning curves: CSV reading, per-block means, mean and 95% CI over seeds, and plotting."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from scipy import stats


def read_curve(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(sim_hours, hold_time_s) arrays of a curve.csv written by the trainer."""
    with Path(path).open(newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and not {"sim_hours", "hold_time_s"} <= set(rows[0]):
        raise ValueError(f"{path}: not a learning-curve CSV (need sim_hours, hold_time_s)")
    return (np.array([float(r["sim_hours"]) for r in rows]),
            np.array([float(r["hold_time_s"]) for r in rows]))


def block_means(hours: np.ndarray, holds: np.ndarray, block_hours: float,
                total_hours: float | None = None) -> np.ndarray:
    """Mean hold time of the episodes ending in each block [i*b, (i+1)*b) (NaN if none)."""
    total = float(total_hours if total_hours is not None else hours.max(initial=0.0))
    n = max(int(np.ceil(total / block_hours - 1e-9)), 1)
    idx = np.minimum((hours / block_hours).astype(int), n - 1)
    sums = np.bincount(idx, holds, minlength=n)[:n]
    counts = np.bincount(idx, minlength=n)[:n]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)


def mean_ci(blocks: np.ndarray, level: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
    """Per-column mean over seeds (rows) and the half-width of its Student-t 95% interval."""
    blocks = np.atleast_2d(blocks)
    n = blocks.shape[0]
    mean = np.nanmean(blocks, axis=0)
    if n < 2:
        return mean, np.full_like(mean, np.nan)
    sem = np.nanstd(blocks, axis=0, ddof=1) / np.sqrt(n)
    return mean, sem * stats.t.ppf(0.5 + level / 2, n - 1)


def plot_curves(groups: dict[str, list[str | Path]], out_png: str | Path, block_hours: float,
                baselines: dict[str, float] | None = None, title: str = "") -> Path:
    """Mean +- 95% CI per block for each labelled group of curve CSVs (one per seed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for label, paths in groups.items():
        curves = [read_curve(p) for p in paths]
        total = min(h.max(initial=0.0) for h, _ in curves)
        blocks = np.array([block_means(h, y, block_hours, total) for h, y in curves])
        mean, ci = mean_ci(blocks)
        x = (np.arange(len(mean)) + 0.5) * block_hours
        line, = ax.plot(x, mean, label=f"{label} (n={len(paths)})")
        if len(paths) > 1:
            ax.fill_between(x, mean - ci, mean + ci, alpha=0.25, color=line.get_color())
    for label, value in (baselines or {}).items():
        ax.axhline(value, linestyle="--", color="grey", linewidth=1)
        ax.annotate(label, (0, value), xytext=(2, 3), textcoords="offset points", fontsize=8)
    ax.set_xlabel("training time (simulated hours)")
    ax.set_ylabel("episode duration (s)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    out_png = Path(out_png)
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return out_png
