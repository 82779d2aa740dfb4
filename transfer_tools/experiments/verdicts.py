"""The rules that turn a paper's claim and our measurement into a verdict (stated once, here).

Words: "agree" (our number is within the claim's tolerance of the paper's, or the qualitative
claim holds significantly); "same direction, different size" (the effect is there but its size
is outside the tolerance); "inconclusive" (the data decide neither way); "disagree" (the data
contradict the claim); "not reached" (neither arm reaches the threshold). Every verdict names
the numbers it was read from. Significance is Holm-adjusted over a comparison's blocks
(keepaway_sim.curve_stats) at the scenario's alpha.

- starts_higher: transfer's first block is higher with adjusted p < alpha -> agree; higher, not
  significant -> inconclusive; lower with adjusted p < alpha -> disagree.
- better_until_h: H = end of the transfer-better significant span from the first block. With a
  paper figure P: agree if |H - P| <= tolerance * P, else same direction, different size
  (inconclusive if the span lasts to the end of a run shorter than P). No such span: disagree
  if baseline is significantly better at first, else inconclusive.
- final_not_worse (non-inferiority): d = transfer - baseline in the last block with its
  two-sided (1 - 2 alpha) Welch interval (one-sided 1 - alpha bounds); margin m = tolerance *
  baseline's last-block mean. agree if low > -m; disagree if high < -m; else inconclusive.
- threshold_*: transfer reaches the threshold before baseline (or only transfer does) ->
  with a paper figure P for transfer's time T: agree if |T - P| <= tolerance * P (or T <= P when
  the paper's figure is an upper bound, "under P h"), else same direction, different size;
  without P: agree. Baseline first (or only baseline) -> disagree. Neither -> not reached.
- baseline_threshold_h ("about P h without transfer"): the baseline's time to the threshold
  over its whole run B: agree if |B - P| <= tolerance * P, else same direction, different size;
  never reached in a run of R h: disagree if R >= (1 + tolerance) * P, else inconclusive (the
  run is too short to tell).
- best_block_s ("the best average with transfer, P s, is better than the best without"): the
  best block mean of each arm's mean curve over its whole run: transfer's best above
  baseline's and within tolerance * P of P -> agree; above but outside -> same direction,
  different size; not above -> disagree.
"""

from __future__ import annotations

from typing import Any

AGREE = "agree"
SIZE = "same direction, different size"
INCONCLUSIVE = "inconclusive"
DISAGREE = "disagree"
NOT_REACHED = "not reached"


def _h(v: float | None) -> str:
    return "-" if v is None else f"{v:g} h"


def _s(v: float | None) -> str:
    return "-" if v is None else f"{v:.2f} s"


def _p(v: float | None) -> str:
    return "-" if v is None else (f"{v:.1e}" if v < 1e-3 else f"{v:.3f}")


def within(ours: float, paper: float, tolerance: float) -> bool:
    """|ours - paper| <= tolerance * |paper| (the tolerance rule of every quantitative claim)."""
    return abs(ours - paper) <= tolerance * abs(paper) + 1e-12


def starts_higher(d: dict[str, Any], alpha: float) -> tuple[str, str]:
    """Verdict and its reason for "transfer starts higher" from one axis' comparison dict."""
    t, b, p = d["transfer_first_s"], d["baseline_first_s"], d["first_block_p_holm"]
    why = f"first block {_s(t)} vs {_s(b)}, Holm p {_p(p)}"
    if t is None or b is None:
        return INCONCLUSIVE, why + " (no data)"
    sig = p is not None and p < alpha
    if t > b:
        return (AGREE if sig else INCONCLUSIVE), why
    return (DISAGREE if sig else INCONCLUSIVE), why


def better_until_h(d: dict[str, Any], paper: float | None, tolerance: float,
                   alpha: float) -> tuple[str, str]:
    """Verdict for "transfer is significantly better until H hours" (paper's H = `paper`)."""
    ours = d["better_until_h"]
    rule = f"paper {_h(paper)}, tolerance +-{100 * tolerance:g}%"
    if ours is None:
        p, t, b = d["first_block_p_holm"], d["transfer_first_s"], d["baseline_first_s"]
        worse = p is not None and p < alpha and t is not None and b is not None and t < b
        why = f"ours: no significant transfer advantage in the first block (Holm p {_p(p)})"
        return (DISAGREE if worse else INCONCLUSIVE), f"{why}; {rule}"
    why = f"ours {_h(ours)}; {rule}"
    if paper is None or within(ours, paper, tolerance):
        return AGREE, why
    horizon = d.get("horizon_h")
    if horizon is not None and ours >= horizon - 1e-9 and paper > horizon:
        return INCONCLUSIVE, f"{why}; better in every block, but the run ends at {_h(horizon)}"
    return SIZE, why


def final_not_worse(d: dict[str, Any], tolerance: float) -> tuple[str, str]:
    """Non-inferiority of transfer's last block against baseline's, margin tolerance * baseline."""
    b, diff, low, high = (d["baseline_final_s"], d["final_diff_s"], d["final_diff_low_s"],
                          d["final_diff_high_s"])
    if b is None or low is None or high is None:
        return INCONCLUSIVE, "last block: fewer than 2 trials per arm"
    margin = tolerance * abs(b)
    why = (f"last block {_s(d['transfer_final_s'])} vs {_s(b)}: difference {diff:+.2f} s, "
           f"one-sided bounds [{low:+.2f}, {high:+.2f}] s, margin -{margin:.2f} s "
           f"({100 * tolerance:g}% of baseline)")
    if low > -margin:
        return AGREE, why
    if high < -margin:
        return DISAGREE, why
    return INCONCLUSIVE, why


def threshold(d: dict[str, Any], paper: float | None, tolerance: float,
              paper_is_bound: bool) -> tuple[str, str]:
    """Verdict for "transfer reaches the threshold sooner" (and in about `paper` hours)."""
    t, b = d.get("transfer_threshold_h"), d.get("baseline_threshold_h")
    rule = ("" if paper is None else
            f"; paper {'under ' if paper_is_bound else ''}{_h(paper)}"
            + ("" if paper_is_bound else f", tolerance +-{100 * tolerance:g}%"))
    why = f"transfer {_h(t)} vs baseline {_h(b)}{rule}"
    if t is None:
        return (DISAGREE if b is not None else NOT_REACHED), why
    if b is not None and t >= b:
        return DISAGREE, why
    if paper is None:
        return AGREE, why
    ok = t <= paper if paper_is_bound else within(t, paper, tolerance)
    return (AGREE if ok else SIZE), why


def baseline_threshold(d: dict[str, Any], paper: float | None,
                       tolerance: float) -> tuple[str, str]:
    """Verdict for "without transfer the threshold takes about `paper` hours"."""
    b, run = d.get("baseline_run_threshold_h"), d.get("baseline_run_h")
    rule = "" if paper is None else f"; paper about {_h(paper)}, tolerance +-{100 * tolerance:g}%"
    if b is None:
        why = f"baseline never reaches it in its {_h(run)}{rule}"
        if paper is not None and run is not None and run >= (1.0 + tolerance) * paper:
            return DISAGREE, why
        return (INCONCLUSIVE if paper is not None else NOT_REACHED), why + (
            " (run too short to tell)" if paper is not None else "")
    why = f"baseline {_h(b)} (run of {_h(run)}){rule}"
    if paper is None or within(b, paper, tolerance):
        return AGREE, why
    return SIZE, why


def best_block(d: dict[str, Any], paper: float | None, tolerance: float) -> tuple[str, str]:
    """Verdict for "transfer's best average (about `paper` s) beats the baseline's best"."""
    t, b = d.get("transfer_best_s"), d.get("baseline_best_s")
    rule = "" if paper is None else f"; paper {_s(paper)}, tolerance +-{100 * tolerance:g}%"
    why = (f"best block transfer {_s(t)} in {_h(d.get('transfer_run_h'))} vs baseline {_s(b)} "
           f"in {_h(d.get('baseline_run_h'))}{rule}")
    if t is None or b is None:
        return INCONCLUSIVE, why + " (no data)"
    if t <= b:
        return DISAGREE, why
    if paper is None or within(t, paper, tolerance):
        return AGREE, why
    return SIZE, why


def check_claim(claim, comp: dict[str, Any], alpha: float, quick: bool) -> dict[str, Any]:
    """Our numbers for a claim's metric, its verdict and the reason (with the numbers)."""
    tg, tt = comp["target"], comp["total"]
    m = claim.metric
    if m == "starts_higher":
        ours: Any = [tg["transfer_first_s"], tg["baseline_first_s"], tg["first_block_p_holm"]]
        verdict, why = starts_higher(tg, alpha)
    elif m == "better_until_h":
        ours = tg["better_until_h"]
        verdict, why = better_until_h(tg, claim.paper, claim.tolerance, alpha)
    elif m == "final_not_worse":
        ours = [tg["transfer_final_s"], tg["baseline_final_s"], tg["final_diff_low_s"]]
        verdict, why = final_not_worse(tg, claim.tolerance)
    elif m in ("threshold_total_h", "threshold_target_h"):
        d = tt if m == "threshold_total_h" else tg
        ours = [d.get("transfer_threshold_h"), d.get("baseline_threshold_h")]
        verdict, why = threshold(d, claim.paper, claim.tolerance, claim.paper_is_bound)
    elif m == "baseline_threshold_h":
        ours = [tg.get("baseline_run_threshold_h"), tg.get("baseline_run_h")]
        verdict, why = baseline_threshold(tg, claim.paper, claim.tolerance)
    elif m == "best_block_s":
        ours = [tg.get("transfer_best_s"), tg.get("baseline_best_s")]
        verdict, why = best_block(tg, claim.paper, claim.tolerance)
    else:
        raise ValueError(f"unknown claim metric {m!r}")
    if quick:
        verdict = "not assessed (quick run)"
    return {"text": claim.text, "metric": m, "paper": claim.paper, "ours": ours,
            "verdict": verdict, "reason": why, "tolerance": claim.tolerance}
