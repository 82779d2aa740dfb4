"""Statistics of benchmark episodes: mean hold time with a 95% CI and how the episodes ended."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keepaway_sim import layout as L
from keepaway_sim.curve_stats import sample_mean_ci
from keepaway_sim.batched import run_episodes
from keepaway_sim.task import TaskConfig


@dataclass(frozen=True)
class HoldSummary:
    """Hold-time statistics over a set of episodes."""

    episodes: int
    mean_s: float
    """Mean episode duration (s)."""
    ci95_s: float
    """Half-width of the 95% t confidence interval of the mean (s)."""
    std_s: float
    share_ball_out: float
    share_taken: float

    def line(self) -> str:
        """One-line human summary."""
        return (f"{self.episodes} episodes  hold {self.mean_s:6.2f} +- {self.ci95_s:4.2f} s  "
                f"ball out {100 * self.share_ball_out:5.1f}%  taken "
                f"{100 * self.share_taken:5.1f}%")


def summarize(cycles: np.ndarray, end_reason: np.ndarray) -> HoldSummary:
    """HoldSummary of episode lengths (cycles) and end reasons (layout.END_*)."""
    secs = 0.1 * np.asarray(cycles, dtype=float)
    n = secs.shape[0]
    if n == 0:
        raise ValueError("no episodes to summarize")
    std = float(secs.std(ddof=1)) if n > 1 else 0.0
    mean, half, _ = sample_mean_ci(secs)
    reason = np.asarray(end_reason)
    return HoldSummary(n, mean, half, std, float(np.mean(reason == L.END_BALL_OUT)),
                       float(np.mean(reason == L.END_TAKEN)))


def evaluate(task: TaskConfig, policy: str, n_episodes: int = 1000, seed: int = 0,
             noise: bool = True, n_games: int = 16) -> HoldSummary:
    """Play n_episodes of a benchmark policy (batched kernel) and summarize them."""
    rec = run_episodes(task, policy, n_episodes, seed=seed, noise=noise, n_games=n_games)
    return summarize(rec.cycles, rec.end_reason)
