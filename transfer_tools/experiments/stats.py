"""Learning-curve statistics across trials: block resampling, 95% t-intervals, Welch's t-test,
time to a hold-time threshold and the spans of simulated hours where two arms differ.

Conventions (used everywhere in the experiments):
- A curve is (episode end time in simulated hours, hold time in s) per episode.
- Block i covers (i*b, (i+1)*b] hours; its value is the mean hold time of the episodes that end
  in it (NaN if none). A block's time on plots is its centre; for thresholds it is its end.
- Statistics per block ignore NaN trials (n counts the trials with a value).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats as sps


def block_means(hours: np.ndarray, holds: np.ndarray, block_hours: float, n_blocks: int,
                offset_hours: float = 0.0) -> np.ndarray:
    """Mean hold time per block (i*b, (i+1)*b] of a curve shifted by offset_hours (NaN if none).

    Episodes past the last block are dropped; an offset (e.g. source training time, for the
    total-time axis) leaves the blocks before it empty."""
    if block_hours <= 0 or n_blocks < 1:
        raise ValueError(f"need block_hours > 0 and n_blocks >= 1, got {block_hours}, {n_blocks}")
    t = np.asarray(hours, dtype=np.float64) + offset_hours
    y = np.asarray(holds, dtype=np.float64)
    idx = np.ceil(t / block_hours - 1e-9).astype(np.int64) - 1
    keep = (idx >= 0) & (idx < n_blocks)
    sums = np.bincount(idx[keep], y[keep], minlength=n_blocks)
    counts = np.bincount(idx[keep], minlength=n_blocks)
    out = np.full(n_blocks, np.nan)
    np.divide(sums, counts, out=out, where=counts > 0)
    return out


def resample(curves: list[tuple[np.ndarray, np.ndarray]], block_hours: float, n_blocks: int,
             offsets: list[float] | None = None) -> np.ndarray:
    """Trials x blocks matrix of block means for several curves on common blocks."""
    offsets = offsets if offsets is not None else [0.0] * len(curves)
    return np.array([block_means(h, y, block_hours, n_blocks, o)
                     for (h, y), o in zip(curves, offsets)]).reshape(len(curves), n_blocks)


@dataclass(frozen=True)
class BlockStats:
    """Per-block mean, 95% t-interval half-width and number of trials with a value."""

    mean: np.ndarray
    half_width: np.ndarray
    n: np.ndarray

    @property
    def low(self) -> np.ndarray:
        return self.mean - self.half_width

    @property
    def high(self) -> np.ndarray:
        return self.mean + self.half_width


def mean_ci(blocks: np.ndarray, level: float = 0.95) -> BlockStats:
    """Mean over trials (rows) per block with the Student-t CI half-width (NaN if n < 2)."""
    x = np.atleast_2d(np.asarray(blocks, dtype=np.float64))
    n = np.sum(~np.isnan(x), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n > 0, np.nansum(x, axis=0) / np.maximum(n, 1), np.nan)
        dev = np.where(np.isnan(x), 0.0, x - mean) ** 2
        sd = np.sqrt(np.sum(dev, axis=0) / np.maximum(n - 1, 1))
        t = sps.t.ppf(0.5 + level / 2.0, np.maximum(n - 1, 1))
        half = np.where(n >= 2, t * sd / np.sqrt(np.maximum(n, 1)), np.nan)
    return BlockStats(mean, half, n)


def welch(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Welch's t statistic and two-sided p per block of two trials x blocks matrices.

    NaN where either side has fewer than 2 values or both have zero variance."""
    a = np.atleast_2d(np.asarray(a, dtype=np.float64))
    b = np.atleast_2d(np.asarray(b, dtype=np.float64))
    if a.shape[1] != b.shape[1]:
        raise ValueError(f"block counts differ: {a.shape[1]} vs {b.shape[1]}")
    t = np.full(a.shape[1], np.nan)
    p = np.full(a.shape[1], np.nan)
    for j in range(a.shape[1]):
        x, y = a[:, j][~np.isnan(a[:, j])], b[:, j][~np.isnan(b[:, j])]
        if len(x) < 2 or len(y) < 2 or (np.var(x) == 0 and np.var(y) == 0):
            continue
        r = sps.ttest_ind(x, y, equal_var=False)
        t[j], p[j] = float(r.statistic), float(r.pvalue)
    return t, p


def time_to_threshold(mean: np.ndarray, threshold: float, block_hours: float,
                      offset_hours: float = 0.0, interpolate: bool = True) -> float | None:
    """Simulated hours until the mean curve first reaches `threshold` (None if it never does).

    Block-wise: the end of the first block whose mean >= threshold. Interpolated: linear between
    the ends of the block before it and that block (the first block interpolates from its own
    value, i.e. equals block-wise). `offset_hours` is added (e.g. source time for total time)."""
    m = np.asarray(mean, dtype=np.float64)
    hit = np.flatnonzero(~np.isnan(m) & (m >= threshold))
    if hit.size == 0:
        return None
    i = int(hit[0])
    end = (i + 1) * block_hours
    if interpolate and i > 0 and not np.isnan(m[i - 1]) and m[i] > m[i - 1]:
        end = i * block_hours + (threshold - m[i - 1]) / (m[i] - m[i - 1]) * block_hours
    return float(end + offset_hours)


@dataclass(frozen=True)
class Span:
    """Contiguous simulated hours (start_h, end_h] where one arm is significantly better."""

    start_h: float
    end_h: float
    better: str  # "transfer" or "baseline"


def significant_spans(transfer: np.ndarray, baseline: np.ndarray, block_hours: float,
                      alpha: float = 0.05) -> list[Span]:
    """Runs of consecutive blocks where Welch's p < alpha, with the arm whose mean is higher."""
    _, p = welch(transfer, baseline)
    diff = mean_ci(transfer).mean - mean_ci(baseline).mean
    spans: list[Span] = []
    for j, pj in enumerate(p):
        if not pj < alpha:
            continue
        better = "transfer" if diff[j] > 0 else "baseline"
        start, end = j * block_hours, (j + 1) * block_hours
        if spans and spans[-1].better == better and np.isclose(spans[-1].end_h, start):
            spans[-1] = Span(spans[-1].start_h, end, better)
        else:
            spans.append(Span(start, end, better))
    return spans


def better_until(spans: list[Span], block_hours: float) -> float | None:
    """End of the transfer-better span that starts in the first block (the paper's "better
    than no-transfer until H hours"); None if transfer is not significantly better at first."""
    if spans and spans[0].better == "transfer" and spans[0].start_h < block_hours - 1e-9:
        return spans[0].end_h
    return None
