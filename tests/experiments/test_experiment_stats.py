"""Experiment statistics on hand-made curves against values computed by hand."""

import math

import numpy as np
import pytest

from transfer_tools.experiments import stats

T_975_DF2 = 4.302652729911275  # Student t quantile 0.975 with 2 degrees of freedom (tables)


def test_block_means_assigns_episodes_by_end_time():
    hours = np.array([0.1, 0.5, 1.0, 1.2, 2.5])
    holds = np.array([2.0, 4.0, 6.0, 8.0, 10.0])
    np.testing.assert_allclose(stats.block_means(hours, holds, 1.0, 3), [4.0, 8.0, 10.0])


def test_block_means_offset_leaves_early_blocks_empty_and_drops_late_episodes():
    hours = np.array([0.1, 0.5, 1.0, 1.2, 2.5])
    holds = np.array([2.0, 4.0, 6.0, 8.0, 10.0])
    out = stats.block_means(hours, holds, 1.0, 3, offset_hours=1.0)
    assert math.isnan(out[0])
    np.testing.assert_allclose(out[1:], [4.0, 8.0])


def test_block_means_rejects_bad_blocks():
    with pytest.raises(ValueError, match="block_hours"):
        stats.block_means(np.array([1.0]), np.array([1.0]), 0.0, 3)


def test_mean_ci_matches_hand_computation():
    blocks = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 9.0]])
    s = stats.mean_ci(blocks)
    np.testing.assert_allclose(s.mean, [3.0, 5.0])
    # column 0: sd 2; column 1: deviations -3, -1, 4 -> variance 26/2 = 13
    np.testing.assert_allclose(s.half_width, [T_975_DF2 * 2.0 / math.sqrt(3),
                                              T_975_DF2 * math.sqrt(13.0) / math.sqrt(3)])
    np.testing.assert_array_equal(s.n, [3, 3])
    np.testing.assert_allclose(s.low, s.mean - s.half_width)


def test_mean_ci_ignores_missing_trials_and_needs_two():
    blocks = np.array([[1.0, np.nan], [3.0, 4.0], [5.0, np.nan]])
    s = stats.mean_ci(blocks)
    np.testing.assert_allclose(s.mean, [3.0, 4.0])
    np.testing.assert_array_equal(s.n, [3, 1])
    assert math.isnan(s.half_width[1])


def test_welch_matches_hand_computation():
    a = np.array([[1.0], [2.0], [3.0], [4.0]])
    b = np.array([[3.0], [4.0], [5.0], [6.0], [7.0]])
    t, p = stats.welch(a, b)
    # means 2.5 / 5, variances 5/3 / 2.5 -> se^2 = 5/12 + 1/2 = 11/12
    se2 = 5.0 / 12.0 + 0.5
    t_hand = (2.5 - 5.0) / math.sqrt(se2)
    df = se2 ** 2 / ((5.0 / 12.0) ** 2 / 3 + 0.5 ** 2 / 4)
    assert t[0] == pytest.approx(t_hand)
    assert t_hand == pytest.approx(-2.6111648, abs=1e-6)
    assert df == pytest.approx(6.98077, abs=1e-4)
    from scipy.stats import t as student
    assert p[0] == pytest.approx(2 * student.sf(abs(t_hand), df))
    assert 0.03 < p[0] < 0.04  # two-sided p of t = -2.61 on about 7 df


def test_welch_undefined_blocks_are_nan():
    a = np.array([[1.0, 2.0], [1.0, np.nan]])
    b = np.array([[1.0, 3.0], [1.0, 4.0]])
    t, p = stats.welch(a, b)
    assert math.isnan(p[0]) and math.isnan(p[1])  # zero variance; one value only


def test_time_to_threshold_block_wise_and_interpolated():
    mean = np.array([3.0, 5.0, 7.0, 8.0])
    assert stats.time_to_threshold(mean, 6.0, 2.0, interpolate=False) == 6.0
    assert stats.time_to_threshold(mean, 6.0, 2.0) == pytest.approx(5.0)  # 4 + (6-5)/(7-5)*2
    assert stats.time_to_threshold(mean, 6.0, 2.0, offset_hours=5.0) == pytest.approx(10.0)
    assert stats.time_to_threshold(mean, 2.0, 2.0) == 2.0  # first block: its end
    assert stats.time_to_threshold(mean, 9.0, 2.0) is None


def test_time_to_threshold_skips_missing_blocks():
    mean = np.array([np.nan, np.nan, 7.0])
    assert stats.time_to_threshold(mean, 6.0, 1.0) == 3.0


def test_significant_spans_merge_runs_and_name_the_better_arm():
    transfer = np.array([[10, 10, 5, 5], [11, 11, 5, 6], [12, 12, 6, 5]], dtype=float)
    baseline = np.array([[1, 2, 5, 9], [2, 1, 6, 8], [1, 1, 5, 9]], dtype=float)
    spans = stats.significant_spans(transfer, baseline, 1.0)
    assert spans == [stats.Span(0.0, 2.0, "transfer"), stats.Span(3.0, 4.0, "baseline")]
    assert stats.better_until(spans, 1.0) == 2.0
    assert stats.better_until(spans[1:], 1.0) is None


def test_resample_stacks_trials():
    curves = [(np.array([0.5, 1.5]), np.array([1.0, 2.0])),
              (np.array([0.2, 0.4, 1.9]), np.array([3.0, 5.0, 7.0]))]
    m = stats.resample(curves, 1.0, 2)
    np.testing.assert_allclose(m, [[1.0, 2.0], [4.0, 7.0]])
