"""A finished run's statistics: per-arm block curves (target and total time), per-comparison
Welch tests (raw and Holm-adjusted p), significant spans, time to threshold and the paper's
claims checked (rules: transfer_tools.experiments.verdicts; conventions: keepaway_sim.curve_stats).

Target time: hours of on-line target learning. Total time: hours since the trial started,
source training and tuple collection included; the source's own episodes are part of the
total-time curve only when the source plays the target's task (e.g. complexification).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from keepaway_sim import curve_stats as stats
from transfer_tools.experiments.config import Scenario
from transfer_tools.experiments.files import read_trial
from transfer_tools.experiments.verdicts import check_claim

AXES = ("target", "total")


def _same_task(arm) -> bool:
    return arm.source is not None and (arm.source.task, arm.source.region_size_m) == (
        arm.target.task, arm.target.region_size_m)


def arm_blocks(sc: Scenario, out: Path) -> dict[str, dict[str, np.ndarray]]:
    """arm -> axis -> trials x blocks matrix of block means (total axis: common to all arms)."""
    b = sc.block_hours
    trials = {arm.name: [read_trial(out, arm.name, i) for i in range(sc.trials)]
              for arm in sc.arms}
    total_h = max(float(t["total_hours"].max(initial=0.0)) for ts in trials.values() for t in ts)
    n_total = stats.n_blocks(total_h, b)
    result = {}
    for arm in sc.arms:
        n_target = stats.n_blocks(arm.target.hours, b)
        rows = {"target": [], "total": []}
        for t in trials[arm.name]:
            tgt = t["phase"] == "target"
            rows["target"].append(stats.block_means(t["phase_hours"][tgt],
                                                    t["hold_time_s"][tgt], b, n_target))
            keep = np.ones_like(tgt) if _same_task(arm) else tgt
            rows["total"].append(stats.block_means(t["total_hours"][keep],
                                                   t["hold_time_s"][keep], b, n_total))
        result[arm.name] = {k: np.array(v) for k, v in rows.items()}
    return result


def _num(x) -> float | None:
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)


def _first(values: np.ndarray) -> float | None:
    ok = np.flatnonzero(~np.isnan(values))
    return _num(values[ok[0]]) if ok.size else None


def _best(mean: np.ndarray) -> float | None:
    ok = mean[~np.isnan(mean)]
    return _num(ok.max()) if ok.size else None


def _whole_runs(sc: Scenario, x: np.ndarray, y: np.ndarray) -> dict[str, Any]:
    """Each arm over its own whole run (arms may run for different hours, e.g. a baseline run
    twice as long): horizon, best block mean and time to the threshold."""
    d: dict[str, Any] = {}
    for side, m in (("transfer", x), ("baseline", y)):
        mean = stats.mean_ci(m).mean
        d[f"{side}_run_h"] = m.shape[1] * sc.block_hours
        d[f"{side}_best_s"] = _best(mean)
        d[f"{side}_run_threshold_h"] = (None if sc.threshold_s is None else
                                        stats.time_to_threshold(mean, sc.threshold_s,
                                                                sc.block_hours))
    return d


def compare(sc: Scenario, blocks: dict, transfer: str, baseline: str) -> dict[str, Any]:
    """Statistics of one transfer arm against its baseline, on both time axes."""
    b = sc.block_hours
    out: dict[str, Any] = {"transfer": transfer, "baseline": baseline}
    for axis in AXES:
        x, y = blocks[transfer][axis], blocks[baseline][axis]
        whole = _whole_runs(sc, x, y) if axis == "target" else {}
        n = min(x.shape[1], y.shape[1])
        x, y = x[:, :n], y[:, :n]
        sx, sy = stats.mean_ci(x), stats.mean_ci(y)
        tests = stats.block_tests(x, y)
        spans = stats.significant_spans(x, y, b, sc.alpha)
        first = int(np.flatnonzero(~np.isnan(sx.mean))[0]) if np.any(~np.isnan(sx.mean)) else 0
        diff, low, high = stats.welch_diff_ci(x[:, -1], y[:, -1], level=1.0 - 2.0 * sc.alpha)
        d: dict[str, Any] = {
            "blocks": n, "horizon_h": n * b,
            "transfer_first_s": _first(sx.mean), "baseline_first_s": _first(sy.mean),
            "first_block_p": _num(tests.p[first]) if n else None,
            "first_block_p_holm": _num(tests.p_holm[first]) if n else None,
            "transfer_final_s": _num(sx.mean[-1]), "baseline_final_s": _num(sy.mean[-1]),
            "final_block_p": _num(tests.p[-1]), "final_block_p_holm": _num(tests.p_holm[-1]),
            "final_diff_s": _num(diff), "final_diff_low_s": _num(low),
            "final_diff_high_s": _num(high),
            "significant_spans": [[s.start_h, s.end_h, s.better] for s in spans],
            "better_until_h": stats.better_until(spans, first * b),
        }
        if sc.threshold_s is not None:
            for side, s in (("transfer", sx), ("baseline", sy)):
                d[f"{side}_threshold_h"] = stats.time_to_threshold(s.mean, sc.threshold_s, b)
                d[f"{side}_threshold_block_h"] = stats.time_to_threshold(
                    s.mean, sc.threshold_s, b, interpolate=False)
        d.update(whole)
        out[axis] = d
    return out


def summarize(sc: Scenario, out: Path, quick: bool) -> dict[str, Any]:
    """The run's summary (JSON-safe) and the block matrices behind it."""
    blocks = arm_blocks(sc, out)
    comps = [compare(sc, blocks, c.transfer, c.baseline) for c in sc.comparisons]
    arms = {}
    for arm in sc.arms:
        s = stats.mean_ci(blocks[arm.name]["target"])
        arms[arm.name] = {"trials": sc.trials, "first_block_s": _first(s.mean),
                          "final_block_s": _num(s.mean[-1]),
                          "final_block_ci": _num(s.half_width[-1])}
    claims = [check_claim(c, comps[c.comparison], sc.alpha, quick) for c in sc.claims]
    return {"scenario": sc.name, "quick": quick, "trials": sc.trials,
            "block_hours": sc.block_hours, "threshold_s": sc.threshold_s, "alpha": sc.alpha,
            "arms": arms, "comparisons": comps, "claims": claims}, blocks
