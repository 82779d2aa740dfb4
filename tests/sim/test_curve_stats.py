"""Learning-curve statistics (keepaway_sim.curve_stats) on hand-made curves, checked by hand."""

import math

import numpy as np
import pytest

from keepaway_sim import curve_stats as stats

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
    spans = stats.significant_spans(transfer, baseline, 1.0, corrected=False)
    assert spans == [stats.Span(0.0, 2.0, "transfer"), stats.Span(3.0, 4.0, "baseline")]
    assert stats.better_until(spans) == 2.0
    assert stats.better_until(spans[1:]) is None
    assert stats.better_until(spans[1:], first_start_h=3.0) is None  # baseline-better span


def test_resample_stacks_trials():
    curves = [(np.array([0.5, 1.5]), np.array([1.0, 2.0])),
              (np.array([0.2, 0.4, 1.9]), np.array([3.0, 5.0, 7.0]))]
    m = stats.resample(curves, 1.0, 2)
    np.testing.assert_allclose(m, [[1.0, 2.0], [4.0, 7.0]])


def test_block_convention_boundary_episode_belongs_to_the_block_ending_there():
    # (0, 1], (1, 2]: 1.0 and 2.0 end blocks 0 and 1; 0.0 and 2.5 are outside and dropped
    hours = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 2.5])
    holds = np.array([100.0, 2.0, 4.0, 6.0, 8.0, 100.0])
    np.testing.assert_allclose(stats.block_means(hours, holds, 1.0, 2), [3.0, 7.0])
    assert stats.n_blocks(2.0, 1.0) == 2 and stats.n_blocks(2.01, 1.0) == 3
    assert stats.n_blocks(0.0, 1.0) == 1
    with pytest.raises(ValueError, match="block_hours"):
        stats.n_blocks(1.0, 0.0)


def test_empty_blocks_are_nan_and_not_counted_in_n():
    curves = [(np.array([0.5, 2.5]), np.array([2.0, 6.0])),   # nothing in (1, 2]
              (np.array([0.5, 1.5, 2.5]), np.array([4.0, 5.0, 8.0]))]
    m = stats.resample(curves, 1.0, 3)
    assert math.isnan(m[0, 1])
    s = stats.mean_ci(m)
    np.testing.assert_array_equal(s.n, [2, 1, 2])
    np.testing.assert_allclose(s.mean, [3.0, 5.0, 7.0])
    assert math.isnan(s.half_width[1])  # one trial: no interval
    assert s.half_width[0] == pytest.approx(12.706204736)  # t(0.975, 1) * sd sqrt(2) / sqrt(2)


def test_sample_mean_ci_by_hand():
    mean, half, n = stats.sample_mean_ci([1.0, 2.0, 3.0, np.nan])
    assert (mean, n) == (2.0, 3)
    assert half == pytest.approx(T_975_DF2 * 1.0 / math.sqrt(3))  # sd 1
    assert math.isnan(stats.sample_mean_ci([5.0])[1])


def test_holm_by_hand():
    p = np.array([0.01, 0.04, 0.03, np.nan, 0.005])
    # m = 4 tested: sorted 0.005, 0.01, 0.03, 0.04 -> 4*0.005, 3*0.01, 2*0.03, 1*0.04
    # = 0.02, 0.03, 0.06, 0.04 -> running max 0.02, 0.03, 0.06, 0.06
    out = stats.holm(p)
    np.testing.assert_allclose(out[[0, 1, 2, 4]], [0.03, 0.06, 0.06, 0.02])
    assert math.isnan(out[3])
    np.testing.assert_allclose(stats.holm(np.array([0.5, 0.9])), [1.0, 1.0])  # capped at 1
    assert np.all(np.isnan(stats.holm(np.array([np.nan]))))


def test_welch_diff_ci_by_hand():
    a, b = [1.0, 2.0, 3.0, 4.0], [3.0, 4.0, 5.0, 6.0, 7.0]
    d, low, high = stats.welch_diff_ci(a, b, level=0.90)
    se2 = 5.0 / 12.0 + 0.5
    df = se2 ** 2 / ((5.0 / 12.0) ** 2 / 3 + 0.5 ** 2 / 4)
    from scipy.stats import t as student
    half = student.ppf(0.95, df) * math.sqrt(se2)
    assert d == -2.5
    assert (low, high) == (pytest.approx(-2.5 - half), pytest.approx(-2.5 + half))
    assert half == pytest.approx(1.8950 * math.sqrt(se2), rel=2e-3)  # t(0.95, ~7 df) ~ 1.895
    assert math.isnan(stats.welch_diff_ci([1.0], b)[1])


def test_significant_spans_holm_drops_a_block_only_raw_p_calls_significant():
    # block 0: a large effect; block 1: raw p ~ 0.035 (the Welch example above); block 2: equal
    # means (p = 1). Holm over the 3 blocks: 3 p_0, max(3 p_0, 2 p_1) ~ 0.07, 1
    transfer = np.array([[10.0, 3.0, 5.0], [11.0, 4.0, 6.0], [12.0, 5.0, 7.0], [11.0, 6.0, 5.0],
                         [10.5, 7.0, 6.0]])
    baseline = np.array([[1.0, 1.0, 6.0], [2.0, 2.0, 5.0], [1.0, 3.0, 7.0], [2.0, 4.0, 6.0],
                         [1.5, np.nan, 5.0]])
    tests = stats.block_tests(transfer, baseline)
    assert tests.p[1] == pytest.approx(0.0349, abs=1e-3) and tests.p[2] == pytest.approx(1.0)
    assert tests.p_holm[1] == pytest.approx(2 * tests.p[1]) and tests.p_holm[1] > 0.05
    assert tests.p_holm[0] == pytest.approx(3 * tests.p[0]) and tests.p_holm[2] == 1.0
    assert stats.significant_spans(transfer, baseline, 1.0, corrected=False) == [
        stats.Span(0.0, 2.0, "transfer")]
    assert stats.significant_spans(transfer, baseline, 1.0) == [stats.Span(0.0, 1.0, "transfer")]
