"""Learning-curve figure and tables of a run: mean with 95% band per arm, target and total time."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from keepaway_sim.outputs import atomic_path
from keepaway_sim import curve_stats as stats
from transfer_tools.experiments.analysis import AXES
from transfer_tools.experiments.config import Scenario
from transfer_tools.experiments.files import write_rows

AXIS_LABEL = {"target": "target-task training time (simulated hours)",
              "total": "total training time, source + collection included (simulated hours)"}


def plot_run(sc: Scenario, blocks: dict, path: Path, quick: bool, tag: str = "") -> Path:
    """Two panels (target time, total time), every arm's mean curve with its 95% CI band."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    b = sc.block_hours
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4), sharey=True)
    for ax, axis in zip(axes, AXES):
        for arm in sc.arms:
            s = stats.mean_ci(blocks[arm.name][axis])
            full = s.n == sc.trials  # plot only blocks every trial reaches (tables keep all)
            x = (np.arange(len(s.mean)) + 0.5) * b
            mean = np.where(full, s.mean, np.nan)
            line, = ax.plot(x, mean, label=f"{arm.name} (n={sc.trials})")
            if sc.trials > 1:
                ax.fill_between(x, np.where(full, s.low, np.nan), np.where(full, s.high, np.nan),
                                alpha=0.2, color=line.get_color())
        if sc.threshold_s is not None:
            ax.axhline(sc.threshold_s, linestyle="--", color="grey", linewidth=1)
        ax.set_xlabel(AXIS_LABEL[axis], fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("episode duration (s)")
    axes[0].legend(loc="lower right", fontsize=8)
    tag = " [QUICK smoke run: not a reproduction]" if quick else (f" [{tag}]" if tag else "")
    fig.suptitle(f"{sc.name}: mean and 95% CI over {sc.trials} trials{tag}", fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=100)
    plt.close(fig)
    return path


def write_tables(sc: Scenario, blocks: dict, out: Path) -> list[Path]:
    """curves.csv (per arm, axis, block: mean, CI, n) and tests.csv (per comparison, block)."""
    b = sc.block_hours
    rows = []
    for arm in sc.arms:
        for axis in AXES:
            s = stats.mean_ci(blocks[arm.name][axis])
            for j in range(len(s.mean)):
                rows.append([arm.name, axis, round((j + 1) * b, 9), _f(s.mean[j]),
                             _f(s.low[j]), _f(s.high[j]), int(s.n[j])])
    curves = out / "curves.csv"
    write_rows(curves, ["arm", "axis", "block_end_h", "mean_s", "ci_low_s", "ci_high_s", "n"],
               rows)
    rows = []
    for c in sc.comparisons:
        for axis in AXES:
            x, y = blocks[c.transfer][axis], blocks[c.baseline][axis]
            n = min(x.shape[1], y.shape[1])
            r = stats.block_tests(x[:, :n], y[:, :n])
            for j in range(n):
                rows.append([c.transfer, c.baseline, axis, round((j + 1) * b, 9), _f(r.t[j]),
                             _f(r.p[j]), _f(r.p_holm[j]), bool(r.p_holm[j] < sc.alpha)])
    tests = out / "tests.csv"  # significant: Holm-adjusted p < alpha (keepaway_sim.curve_stats)
    write_rows(tests, ["transfer", "baseline", "axis", "block_end_h", "welch_t", "p", "p_holm",
                       "significant"], rows)
    return [curves, tests]


def _f(v: float) -> str:
    return "" if np.isnan(v) else f"{v:.4f}"
