"""Learning-curve statistics: the one copy used by every curve, table, report and benchmark.

Conventions (stated once, here; every caller follows them):
- A curve is (episode end time in simulated hours, hold time in s), one pair per episode.
- Block i (0-based) of width b covers (i*b, (i+1)*b]: an episode belongs to the block its end
  time falls in, so one ending exactly on a boundary belongs to the block ending there. Episodes
  ending at time <= 0 or after the last block are dropped (never lumped into the last block).
  A block's time is its centre on plots and its end for thresholds and tables.
- A block without episodes has the value NaN. Statistics over trials (rows) exclude NaN: n is
  the number of trials with a value, so an empty block never counts in n.
- Intervals are two-sided Student-t intervals of the mean (scipy), 95% by default; NaN if n < 2.
- Two arms are compared per block with Welch's t-test (scipy). The blocks of one comparison on
  one axis are one family: their p-values are adjusted with Holm's step-down method (controls
  the family-wise error rate), and significance is read from the adjusted p; both are reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats as sps

_EPS = 1e-9


def n_blocks(total_hours: float, block_hours: float) -> int:
    """Number of blocks of width block_hours that cover (0, total_hours] (at least 1)."""
    if not block_hours > 0:
        raise ValueError(f"block_hours must be > 0, got {block_hours}")
    return max(int(math.ceil(float(total_hours) / block_hours - _EPS)), 1)


def block_means(hours: np.ndarray, holds: np.ndarray, block_hours: float, n_blocks: int,
                offset_hours: float = 0.0) -> np.ndarray:
    """Mean hold time per block (i*b, (i+1)*b] of a curve shifted by offset_hours (NaN if none).

    Episodes past the last block are dropped; an offset (e.g. source training time, for the
    total-time axis) leaves the blocks before it empty."""
    if not block_hours > 0 or n_blocks < 1:
        raise ValueError(f"need block_hours > 0 and n_blocks >= 1, got {block_hours}, {n_blocks}")
    t = np.asarray(hours, dtype=np.float64) + offset_hours
    y = np.asarray(holds, dtype=np.float64)
    if t.shape != y.shape:
        raise ValueError(f"hours and holds differ in length: {t.shape} vs {y.shape}")
    idx = np.ceil(t / block_hours - _EPS).astype(np.int64) - 1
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
    """Per-block mean, t-interval half-width and number of trials with a value."""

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


def sample_mean_ci(values, level: float = 0.95) -> tuple[float, float, int]:
    """(mean, t-interval half-width, n) of one sample, NaN values excluded (half NaN if n < 2)."""
    s = mean_ci(np.asarray(values, dtype=np.float64).reshape(-1, 1), level)
    return float(s.mean[0]), float(s.half_width[0]), int(s.n[0])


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


def welch_diff_ci(a, b, level: float = 0.90) -> tuple[float, float, float]:
    """(mean(a) - mean(b), low, high) with the Welch-Satterthwaite t interval at `level`.

    A two-sided 90% interval gives the one-sided 95% bounds of a non-inferiority reading.
    The bounds are NaN if either sample has fewer than 2 values."""
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    x, y = x[~np.isnan(x)], y[~np.isnan(y)]
    if len(x) == 0 or len(y) == 0:
        return math.nan, math.nan, math.nan
    d = float(x.mean() - y.mean())
    if len(x) < 2 or len(y) < 2:
        return d, math.nan, math.nan
    vx, vy = x.var(ddof=1) / len(x), y.var(ddof=1) / len(y)
    se2 = vx + vy
    if se2 == 0:
        return d, d, d
    df = se2 ** 2 / (vx ** 2 / (len(x) - 1) + vy ** 2 / (len(y) - 1))
    half = float(sps.t.ppf(0.5 + level / 2.0, df) * math.sqrt(se2))
    return d, d - half, d + half


def holm(p: np.ndarray) -> np.ndarray:
    """Holm's step-down adjusted p-values of one family (NaN entries are not tested, stay NaN).

    The k-th smallest of m p-values becomes max over j <= k of min(1, (m - j + 1) p_(j))."""
    p = np.asarray(p, dtype=np.float64)
    out = np.full(p.shape, np.nan)
    ok = np.flatnonzero(~np.isnan(p))
    m = ok.size
    if m == 0:
        return out
    order = ok[np.argsort(p[ok], kind="stable")]
    adjusted = np.minimum(1.0, (m - np.arange(m)) * p[order])
    out[order] = np.maximum.accumulate(adjusted)
    return out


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


@dataclass(frozen=True)
class BlockTests:
    """Per-block Welch tests of one comparison: t, raw p and Holm-adjusted p."""

    t: np.ndarray
    p: np.ndarray
    p_holm: np.ndarray


def block_tests(transfer: np.ndarray, baseline: np.ndarray) -> BlockTests:
    """Welch's test per block and the Holm adjustment over the blocks tested."""
    t, p = welch(transfer, baseline)
    return BlockTests(t, p, holm(p))


def significant_spans(transfer: np.ndarray, baseline: np.ndarray, block_hours: float,
                      alpha: float = 0.05, corrected: bool = True) -> list[Span]:
    """Runs of consecutive blocks where Welch's p < alpha (Holm-adjusted unless corrected is
    False), each with the arm whose mean is higher."""
    tests = block_tests(transfer, baseline)
    p = tests.p_holm if corrected else tests.p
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


def better_until(spans: list[Span], first_start_h: float = 0.0) -> float | None:
    """End of the transfer-better span that starts at first_start_h (the start of the first
    block with data): the paper's "better than no-transfer until H hours"; None if transfer is
    not significantly better there."""
    if spans and spans[0].better == "transfer" and spans[0].start_h <= first_start_h + _EPS:
        return spans[0].end_h
    return None
