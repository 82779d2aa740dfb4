"""A finished run's statistics: per-arm block curves (target and total time), per-comparison
Welch tests, significant spans, time to threshold and the paper's claims checked.

Target time: hours of on-line target learning. Total time: hours since the trial started,
source training and tuple collection included; the source's own episodes are part of the
total-time curve only when the source plays the target's task (e.g. complexification).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from transfer_tools.experiments import stats
from transfer_tools.experiments.config import Scenario
from transfer_tools.experiments.files import read_trial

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
    n_total = max(int(math.ceil(total_h / b - 1e-9)), 1)
    result = {}
    for arm in sc.arms:
        n_target = max(int(math.ceil(arm.target.hours / b - 1e-9)), 1)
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


def compare(sc: Scenario, blocks: dict, transfer: str, baseline: str) -> dict[str, Any]:
    """Statistics of one transfer arm against its baseline, on both time axes."""
    b = sc.block_hours
    out: dict[str, Any] = {"transfer": transfer, "baseline": baseline}
    for axis in AXES:
        x, y = blocks[transfer][axis], blocks[baseline][axis]
        n = min(x.shape[1], y.shape[1])
        x, y = x[:, :n], y[:, :n]
        sx, sy = stats.mean_ci(x), stats.mean_ci(y)
        _, p = stats.welch(x, y)
        spans = stats.significant_spans(x, y, b, sc.alpha)
        first = int(np.flatnonzero(~np.isnan(sx.mean))[0]) if np.any(~np.isnan(sx.mean)) else 0
        d: dict[str, Any] = {
            "blocks": n,
            "transfer_first_s": _first(sx.mean), "baseline_first_s": _first(sy.mean),
            "first_block_p": _num(p[first]) if n else None,
            "transfer_final_s": _num(sx.mean[-1]), "baseline_final_s": _num(sy.mean[-1]),
            "final_block_p": _num(p[-1]),
            "significant_spans": [[s.start_h, s.end_h, s.better] for s in spans],
            "better_until_h": None,
        }
        if spans and spans[0].better == "transfer" and spans[0].start_h <= first * b + 1e-9:
            d["better_until_h"] = spans[0].end_h
        if sc.threshold_s is not None:
            for side, s in (("transfer", sx), ("baseline", sy)):
                d[f"{side}_threshold_h"] = stats.time_to_threshold(s.mean, sc.threshold_s, b)
                d[f"{side}_threshold_block_h"] = stats.time_to_threshold(
                    s.mean, sc.threshold_s, b, interpolate=False)
        out[axis] = d
    return out


def check_claim(claim, comp: dict[str, Any], quick: bool) -> dict[str, Any]:
    """Our value for a claim's metric and a verdict: agree, differ or not assessed."""
    tg, tt = comp["target"], comp["total"]
    ours: Any = None
    verdict = "differ"
    if claim.metric == "starts_higher":
        ours = [tg["transfer_first_s"], tg["baseline_first_s"], tg["first_block_p"]]
        ok = ours[0] is not None and ours[1] is not None and ours[0] > ours[1]
        sig = ours[2] is not None and ours[2] < 0.05
        verdict = "agree" if ok and sig else ("agree (not significant)" if ok else "differ")
    elif claim.metric == "better_until_h":
        ours = tg["better_until_h"]
        verdict = "agree" if ours is not None else "differ"
    elif claim.metric == "final_not_worse":
        ours = [tg["transfer_final_s"], tg["baseline_final_s"], tg["final_block_p"]]
        worse = ours[2] is not None and ours[2] < 0.05 and ours[0] < ours[1]
        verdict = "differ" if worse else "agree"
    elif claim.metric in ("threshold_total_h", "threshold_target_h"):
        d = tt if claim.metric == "threshold_total_h" else tg
        ours = [d.get("transfer_threshold_h"), d.get("baseline_threshold_h")]
        if ours[0] is None:
            verdict = "differ" if ours[1] is not None else "not reached"
        else:
            verdict = "agree" if ours[1] is None or ours[0] < ours[1] else "differ"
    if quick:
        verdict = "not assessed (quick run)"
    return {"text": claim.text, "metric": claim.metric, "paper": claim.paper, "ours": ours,
            "verdict": verdict}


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
    claims = [check_claim(c, comps[c.comparison], quick) for c in sc.claims]
    return {"scenario": sc.name, "quick": quick, "trials": sc.trials,
            "block_hours": sc.block_hours, "threshold_s": sc.threshold_s, "alpha": sc.alpha,
            "arms": arms, "comparisons": comps, "claims": claims}, blocks
