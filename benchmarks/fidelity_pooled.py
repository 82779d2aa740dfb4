"""Fidelity pooled over seeds: one server19 calibration row for several switch sets, compared.

Usage: python benchmarks/fidelity_pooled.py [--policy hand_coded] [--seeds 20] [--episodes 600]
           [--perception server] [--ut-takers] [--stamina INC]
           [--variant NAME=field=value,field=value ...]
Plays `--episodes` episodes of the policy for each of `--seeds` seeds (benchmarks/fidelity.py's
row: run_episodes, 3v2 on 20 m, `server19`), for the base configuration and each variant (the
base plus KeepawayParams overrides, e.g. `body=reset_keeps_body=True`), pools the seeds'
episodes and prints per configuration the mean [95% t interval], median, p10 / p90, ball-out
share and its offset from the real server (issue 11), then each variant against the base:
the pooled difference (Welch), the per-seed paired difference, the seeds on which it is
higher and the Mann-Whitney p of the hold times. Same seeds for every configuration.
--stamina INC: every configuration with the server's stamina model (ServerParams.stamina) at
stamina_inc_max INC.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time

import numpy as np
from scipy import stats

from keepaway_sim import KeepawayParams, TaskConfig, layout as L, run_episodes
from keepaway_sim.curve_stats import sample_mean_ci
from keepaway_sim.params import physics_preset

REAL = {"random": (5.14, 26.5), "always_hold": (3.04, 44.8), "hand_coded": (12.60, 51.4)}
"""Real-server mean hold (s) and ball-out share (%) of issue 11's calibration."""


def parse_variant(text: str) -> tuple[str, dict]:
    """'NAME=field=value,field=value' -> (NAME, overrides); ValueError naming what is wrong."""
    name, sep, rest = text.partition("=")
    if not sep or not name or not rest:
        raise ValueError(f"--variant {text!r}: expected NAME=field=value[,field=value]")
    known = {f.name for f in dataclasses.fields(KeepawayParams)}
    out = {}
    for item in rest.split(","):
        key, sep, value = item.partition("=")
        if not sep or key not in known:
            raise ValueError(f"--variant {text!r}: {key!r} is not a KeepawayParams field")
        default = getattr(KeepawayParams(), key)
        if isinstance(default, bool):
            if value not in ("True", "False"):
                raise ValueError(f"--variant {text!r}: {key} must be True or False")
            out[key] = value == "True"
        elif isinstance(default, str):
            out[key] = value
        else:
            out[key] = type(default)(value)
    KeepawayParams(**out)  # the dataclass's own checks
    return name, out


def play(policy: str, seeds: int, episodes: int, keepaway: KeepawayParams,
         stamina_inc: float | None = None):
    """(hold times s, ball-out flags) per seed."""
    task = TaskConfig(3, 2, 20.0, "server19")
    server = physics_preset("server19")
    if stamina_inc is not None:
        server = dataclasses.replace(server, stamina=True, stamina_inc_max=stamina_inc)
    per = []
    for s in range(seeds):
        rec = run_episodes(task, policy, episodes, seed=s, params=server, behaviour=keepaway)
        per.append((0.1 * rec.cycles.astype(float), rec.end_reason == L.END_BALL_OUT))
    return per


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", choices=sorted(REAL), default="hand_coded")
    p.add_argument("--seeds", type=int, default=20)
    p.add_argument("--episodes", type=int, default=600, help="episodes per seed")
    p.add_argument("--perception", choices=list(L.PERCEPTION_MODES), default="server")
    p.add_argument("--ut-takers", action="store_true",
                   help="taker_rush_held_ball False in every configuration (the UT takers)")
    p.add_argument("--stamina", type=float, metavar="INC",
                   help="the server's stamina model at stamina_inc_max INC (default 45)")
    p.add_argument("--variant", action="append", default=[], metavar="NAME=FIELD=VALUE,...")
    args = p.parse_args(argv)
    if args.seeds < 2 or args.episodes < 2:
        print("fidelity_pooled: error: --seeds and --episodes must be >= 2", file=sys.stderr)
        return 2
    if args.stamina is not None and not (np.isfinite(args.stamina) and args.stamina >= 0):
        print(f"fidelity_pooled: error: --stamina must be a finite number >= 0, got "
              f"{args.stamina}", file=sys.stderr)
        return 2
    base = {"perception": args.perception}
    if args.ut_takers:
        base["taker_rush_held_ball"] = False
    try:
        KeepawayParams(**base)
        variants = [("base", {})] + [parse_variant(v) for v in args.variant]
    except ValueError as e:
        print(f"fidelity_pooled: error: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    real_mean, real_out = REAL[args.policy]
    print(f"`python benchmarks/fidelity_pooled.py {' '.join(argv if argv is not None else sys.argv[1:])}`"
          f": {args.policy}, server19"
          f"{'' if args.stamina is None else f' with stamina_inc_max {args.stamina:g}'}, 3v2 20 m,"
          f" base {base}, {args.seeds} seeds x "
          f"{args.episodes} episodes; real server {real_mean} s, {real_out} % out")
    print("\n| configuration | mean [95% CI] (s) | median | p10 / p90 | ball out | off by | "
          "wall |\n|---|---|---|---|---|---|---|")
    results = {}
    for name, over in variants:
        t0 = time.perf_counter()
        per = play(args.policy, args.seeds, args.episodes, KeepawayParams(**{**base, **over}),
                   args.stamina)
        wall = time.perf_counter() - t0
        hold = np.concatenate([h for h, _ in per])
        out = np.concatenate([o for _, o in per])
        if not np.all(np.isfinite(hold)):
            print(f"fidelity_pooled: error: non-finite hold time in {name}", file=sys.stderr)
            return 1
        mean, half, _ = sample_mean_ci(hold)
        results[name] = (per, hold)
        print(f"| {name} {over or ''} | {mean:.2f} [{mean - half:.2f}, {mean + half:.2f}] | "
              f"{np.median(hold):.2f} | {np.percentile(hold, 10):.1f} / "
              f"{np.percentile(hold, 90):.1f} | {100 * out.mean():.1f} % | "
              f"{100 * (mean - real_mean) / real_mean:+.1f} %, {100 * out.mean() - real_out:+.1f}"
              f" pp | {wall:.0f} s |", flush=True)
    if len(variants) > 1:
        print("\n| variant - base | pooled difference [95% CI] (s), Welch p | per-seed difference "
              "[95% CI] | higher on | Mann-Whitney p |\n|---|---|---|---|---|")
        b_per, b_hold = results["base"]
        for name, _ in variants[1:]:
            v_per, v_hold = results[name]
            w = stats.ttest_ind(v_hold, b_hold, equal_var=False)
            ci = w.confidence_interval(0.95)
            diffs = np.array([v.mean() - b.mean() for (v, _), (b, _) in zip(v_per, b_per)])
            dm, dh, _ = sample_mean_ci(diffs)
            mw = stats.mannwhitneyu(v_hold, b_hold)
            print(f"| {name} | {v_hold.mean() - b_hold.mean():+.2f} [{ci.low:+.2f}, "
                  f"{ci.high:+.2f}], p {w.pvalue:.3g} | {dm:+.2f} [{dm - dh:+.2f}, {dm + dh:+.2f}]"
                  f" | {int((diffs > 0).sum())} of {len(diffs)} | {mw.pvalue:.3g} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
