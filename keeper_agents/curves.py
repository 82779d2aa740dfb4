"""Trainer learning curves: CSV reading and plotting (statistics in keepaway_sim.curve_stats)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from keepaway_sim import curve_stats


def read_curve(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(sim_hours, hold_time_s) arrays of a curve.csv written by the trainer."""
    with Path(path).open(newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and not {"sim_hours", "hold_time_s"} <= set(rows[0]):
        raise ValueError(f"{path}: not a learning-curve CSV (need sim_hours, hold_time_s)")
    return (np.array([float(r["sim_hours"]) for r in rows]),
            np.array([float(r["hold_time_s"]) for r in rows]))


def plot_curves(groups: dict[str, list[str | Path]], out_png: str | Path, block_hours: float,
                baselines: dict[str, float] | None = None, title: str = "") -> Path:
    """Mean +- 95% CI per block for each labelled group of curve CSVs (one per seed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for label, paths in groups.items():
        curves = [read_curve(p) for p in paths]
        total = min(h.max(initial=0.0) for h, _ in curves)  # blocks every seed reaches
        blocks = curve_stats.resample(curves, block_hours,
                                      curve_stats.n_blocks(total, block_hours))
        s = curve_stats.mean_ci(blocks)
        x = (np.arange(len(s.mean)) + 0.5) * block_hours
        line, = ax.plot(x, s.mean, label=f"{label} (n={len(paths)})")
        if len(paths) > 1:
            ax.fill_between(x, s.low, s.high, alpha=0.25, color=line.get_color())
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
