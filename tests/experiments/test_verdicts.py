"""Verdict rules (transfer_tools.experiments.verdicts): each case below read "agree" under the
old rules (any better-until span, "not significantly worse", raw p, any earlier threshold)."""

import math

import numpy as np
import pytest

from keepaway_sim import curve_stats
from transfer_tools.experiments import verdicts as V
from transfer_tools.experiments.config import Claim


def axis(**kw):
    d = {"transfer_first_s": 6.0, "baseline_first_s": 4.0, "first_block_p": 0.001,
         "first_block_p_holm": 0.004, "transfer_final_s": 12.0, "baseline_final_s": 12.0,
         "final_diff_s": 0.0, "final_diff_low_s": -0.5, "final_diff_high_s": 0.5,
         "better_until_h": None}
    d.update(kw)
    return d


def check(metric, paper=None, tolerance=0.2, bound=False, **kw):
    claim = Claim(text="t", metric=metric, paper=paper, tolerance=tolerance, paper_is_bound=bound)
    comp = {"target": axis(**kw), "total": axis(**kw)}
    return V.check_claim(claim, comp, alpha=0.05, quick=False)


def test_better_until_outside_the_tolerance_is_not_agree_and_names_both_numbers():
    c = check("better_until_h", paper=7.0, better_until_h=11.0)  # ours 11 h, paper 7 h
    assert c["verdict"] == V.SIZE
    assert "11 h" in c["reason"] and "7 h" in c["reason"] and "20%" in c["reason"]
    c = check("better_until_h", paper=31.0, better_until_h=36.0)  # 16% off: inside +-20%
    assert c["verdict"] == V.AGREE and "36 h" in c["reason"] and "31 h" in c["reason"]
    assert check("better_until_h", paper=31.0, tolerance=0.1,
                 better_until_h=36.0)["verdict"] == V.SIZE
    assert check("better_until_h", paper=7.0, better_until_h=5.6)["verdict"] == V.AGREE
    # better in every block of a 40 h run against the paper's 500 h: the run is too short
    short = check("better_until_h", paper=500.0, better_until_h=40.0, horizon_h=40.0)
    assert short["verdict"] == V.INCONCLUSIVE and "ends at 40 h" in short["reason"]
    assert check("better_until_h", paper=500.0, better_until_h=30.0,
                 horizon_h=40.0)["verdict"] == V.SIZE


def test_better_until_without_a_span():
    assert check("better_until_h", paper=7.0)["verdict"] == V.INCONCLUSIVE
    worse = check("better_until_h", paper=7.0, transfer_first_s=3.0, first_block_p_holm=0.01)
    assert worse["verdict"] == V.DISAGREE


def test_final_not_worse_is_a_non_inferiority_reading():
    # not significantly different, but the interval reaches below the margin (0.2 x 12 s)
    wide = check("final_not_worse", final_diff_s=-1.0, final_diff_low_s=-3.0,
                 final_diff_high_s=1.0)
    assert wide["verdict"] == V.INCONCLUSIVE and "margin -2.40 s" in wide["reason"]
    tight = check("final_not_worse", final_diff_s=-0.3, final_diff_low_s=-1.0,
                  final_diff_high_s=0.4)
    assert tight["verdict"] == V.AGREE
    worse = check("final_not_worse", final_diff_s=-4.0, final_diff_low_s=-5.0,
                  final_diff_high_s=-3.0)
    assert worse["verdict"] == V.DISAGREE
    assert check("final_not_worse", final_diff_low_s=None)["verdict"] == V.INCONCLUSIVE


def test_starts_higher_reads_the_holm_adjusted_p():
    c = check("starts_higher", first_block_p=0.03, first_block_p_holm=0.09)
    assert c["verdict"] == V.INCONCLUSIVE and "0.090" in c["reason"]
    assert check("starts_higher")["verdict"] == V.AGREE
    assert check("starts_higher", transfer_first_s=3.0)["verdict"] == V.DISAGREE


def test_threshold_with_the_papers_number():
    # transfer first (30 h vs 40 h) but the paper says 17 h: direction only
    c = check("threshold_total_h", paper=17.0, transfer_threshold_h=30.0,
              baseline_threshold_h=40.0)
    assert c["verdict"] == V.SIZE and "30 h" in c["reason"] and "17 h" in c["reason"]
    assert check("threshold_total_h", paper=17.0, transfer_threshold_h=19.0,
                 baseline_threshold_h=40.0)["verdict"] == V.AGREE
    under = dict(transfer_threshold_h=80.0, baseline_threshold_h=None)
    assert check("threshold_total_h", paper=100.0, bound=True, **under)["verdict"] == V.AGREE
    assert check("threshold_total_h", paper=50.0, bound=True, **under)["verdict"] == V.SIZE
    assert check("threshold_target_h", transfer_threshold_h=50.0,
                 baseline_threshold_h=40.0)["verdict"] == V.DISAGREE
    assert check("threshold_target_h")["verdict"] == V.NOT_REACHED


def test_quick_runs_are_not_assessed():
    claim = Claim(text="t", metric="starts_higher")
    c = V.check_claim(claim, {"target": axis(), "total": axis()}, 0.05, quick=True)
    assert c["verdict"] == "not assessed (quick run)"


def test_compare_feeds_the_rules_holm_p_and_the_non_inferiority_interval(tmp_path):
    """analysis.compare on hand-made block matrices: the numbers the rules read."""
    from transfer_tools.experiments.analysis import compare
    from transfer_tools.experiments.config import from_dict
    sc = from_dict({"arms": [{"name": "t", "target": {"representation": "rbf", "hours": 2}},
                             {"name": "b", "target": {"representation": "rbf", "hours": 2}}],
                    "comparisons": [{"transfer": "t", "baseline": "b"}], "trials": 4,
                    "block_hours": 1.0}, "hand")
    x = np.array([[10.0, 3.0], [11.0, 4.0], [12.0, 5.0], [11.0, 6.0]])
    y = np.array([[1.0, 5.0], [2.0, 6.0], [1.0, 7.0], [2.0, 8.0]])
    blocks = {"t": {"target": x, "total": x}, "b": {"target": y, "total": y}}
    d = compare(sc, blocks, "t", "b")["target"]
    t, p = curve_stats.welch(x, y)
    assert d["first_block_p"] == pytest.approx(p[0])
    # Holm over 2 blocks: the smaller p doubled, the larger max(that, itself)
    assert d["first_block_p_holm"] == pytest.approx(2 * p[0]) and p[0] < p[1]
    assert d["final_block_p_holm"] == pytest.approx(max(2 * p[0], p[1]))
    # last block: means 4.5 vs 6.5, both variances 5/3 -> se = sqrt(5/6), df = 6
    from scipy.stats import t as student
    half = student.ppf(0.95, 6) * math.sqrt(5.0 / 6.0)
    assert d["final_diff_s"] == pytest.approx(-2.0)
    assert d["final_diff_low_s"] == pytest.approx(-2.0 - half)
    assert d["better_until_h"] == 1.0 and d["horizon_h"] == 2.0


def test_baseline_threshold_reads_the_baselines_whole_run():
    """"About 700 h without transfer": the baseline's own run, which may outlast the comparison."""
    c = check("baseline_threshold_h", paper=700.0, baseline_run_threshold_h=650.0,
              baseline_run_h=1000.0)
    assert c["verdict"] == V.AGREE and "650 h" in c["reason"] and "700 h" in c["reason"]
    assert check("baseline_threshold_h", paper=700.0, baseline_run_threshold_h=300.0,
                 baseline_run_h=1000.0)["verdict"] == V.SIZE
    never = dict(baseline_run_threshold_h=None)
    short = check("baseline_threshold_h", paper=700.0, baseline_run_h=40.0, **never)
    assert short["verdict"] == V.INCONCLUSIVE and "too short" in short["reason"]
    long = check("baseline_threshold_h", paper=700.0, baseline_run_h=1000.0, **never)
    assert long["verdict"] == V.DISAGREE and "1000 h" in long["reason"]


def test_best_block_needs_transfer_above_baseline_and_near_the_paper():
    kw = dict(transfer_run_h=500.0, baseline_run_h=1000.0)
    c = check("best_block_s", paper=15.0, transfer_best_s=14.2, baseline_best_s=13.0, **kw)
    assert c["verdict"] == V.AGREE and "14.20 s" in c["reason"] and "15.00 s" in c["reason"]
    assert check("best_block_s", paper=15.0, transfer_best_s=8.0, baseline_best_s=7.0,
                 **kw)["verdict"] == V.SIZE
    assert check("best_block_s", paper=15.0, transfer_best_s=14.9, baseline_best_s=15.1,
                 **kw)["verdict"] == V.DISAGREE


def test_compare_reads_each_arm_over_its_own_run():
    """A baseline twice as long as transfer: the comparison stops at 2 blocks, the baseline's
    threshold and best block come from all 4 of its blocks."""
    from transfer_tools.experiments.analysis import compare
    from transfer_tools.experiments.config import from_dict
    sc = from_dict({"arms": [{"name": "t", "target": {"representation": "rbf", "hours": 2}},
                             {"name": "b", "target": {"representation": "rbf", "hours": 4}}],
                    "comparisons": [{"transfer": "t", "baseline": "b"}], "trials": 2,
                    "block_hours": 1.0, "threshold_s": 9.0}, "hand")
    x = np.array([[6.0, 8.0], [6.0, 10.0]])
    y = np.array([[4.0, 5.0, 8.0, 12.0], [4.0, 5.0, 8.0, 10.0]])
    blocks = {"t": {"target": x, "total": x}, "b": {"target": y, "total": y}}
    d = compare(sc, blocks, "t", "b")["target"]
    assert d["horizon_h"] == 2.0 and d["baseline_threshold_h"] is None
    assert (d["transfer_run_h"], d["baseline_run_h"]) == (2.0, 4.0)
    assert (d["transfer_best_s"], d["baseline_best_s"]) == (9.0, 11.0)
    # baseline mean 8 then 11: crosses 9 a third into its 4th block
    assert d["baseline_run_threshold_h"] == pytest.approx(3.0 + 1.0 / 3.0)
    assert d["transfer_run_threshold_h"] == 2.0
