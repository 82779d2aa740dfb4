"""Learning curves of the keeper representations on 3v2 (issue 4 measurements).

Trains independent keepers per representation over several seeds in parallel processes,
measures the hand-coded / random policies on the same simulator, and prints per-block mean and
95% CI, final hold times and learning throughput (sim hours per wall minute) as Markdown.
    python benchmarks/learning_curves.py --reps cmac:40,rbf:30,nn:20 --seeds 5 --jobs 2
    python benchmarks/learning_curves.py --reps neat:100000 --seeds 3 --wall-minutes 20
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from keepaway_sim import curve_stats  # noqa: E402
from keeper_agents.curves import plot_curves, read_curve  # noqa: E402
from keeper_agents.trainer import TrainConfig, evaluate_policy, make_task, train  # noqa: E402
from keepaway_sim.clock import CYCLES_PER_HOUR  # noqa: E402


def run_one(rep: str, hours: float, seed: int, out: str, wall_s: float, shared: bool) -> dict:
    """One training run in its own process; returns its throughput summary."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    cfg = TrainConfig(representation=rep, hours=hours, seed=seed, max_wall_s=wall_s,
                      shared=shared)
    r = train(cfg, out)
    n = len(r.hold_time_s)
    last = slice(int(n * 0.75), n)
    from keepaway_sim.kernel_cache import source_hash
    summary = {"rep": rep, "seed": seed, "episodes": n, "sim_source": source_hash()[:12], "sim_hours": r.total_cycles / CYCLES_PER_HOUR,
               "wall_s": r.wall_s, "hours_per_wall_minute": r.hours_per_wall_minute,
               "final_quarter_hold_s": float(r.hold_time_s[last].mean())}
    Path(out, "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def run_policy(name: str, hours: float, seed: int) -> dict:
    ends, holds, cycles, wall = evaluate_policy(name, make_task(TrainConfig()), hours, seed)
    return {"policy": name, "seed": seed, "episodes": len(holds), "mean_hold_s": holds.mean(),
            "cycles_per_s": cycles / wall, "hours_per_wall_minute": cycles / CYCLES_PER_HOUR / wall * 60}


def fmt_ci(mean: float, ci: float) -> str:
    return f"{mean:.2f} ± {ci:.2f}"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--reps", default="cmac:40,rbf:30,nn:20",
                   help="comma list of name:sim_hours")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--wall-minutes", type=float, default=0.0, help="per-run wall limit (0: none)")
    p.add_argument("--shared", action="store_true", help="one learner shared by the keepers")
    p.add_argument("--block-hours", type=float, default=0.0, help="0: hours / 15")
    p.add_argument("--policy-hours", type=float, default=2.0,
                   help="hours per seed for the benchmark policies (0: skip)")
    p.add_argument("--out", default="runs/learning_curves")
    p.add_argument("--img", default="docs/img")
    p.add_argument("--skip-train", action="store_true", help="only summarise existing runs")
    args = p.parse_args(argv)
    reps = [(r.split(":")[0], float(r.split(":")[1])) for r in args.reps.split(",")]
    out = Path(args.out)
    tag = "_shared" if args.shared else ""
    from keepaway_sim.kernel_cache import source_hash
    print(f"# learning curves, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
          f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"keepaway_sim sources {source_hash()[:12]}")
    jobs = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        if args.policy_hours > 0:
            pol = [pool.submit(run_policy, n, args.policy_hours, s)
                   for n in ("hand_coded", "random") for s in range(args.seeds)]
        if not args.skip_train:
            for rep, hours in reps:
                for s in range(args.seeds):
                    jobs.append(pool.submit(run_one, rep, hours, s, str(out / f"{rep}{tag}"
                                            / f"seed_{s}"), args.wall_minutes * 60, args.shared))
        for j in jobs:
            r = j.result()
            print(f"  done {r['rep']} seed {r['seed']}: {r['sim_hours']:.1f} h in "
                  f"{r['wall_s']:.0f} s, final quarter {r['final_quarter_hold_s']:.2f} s",
                  flush=True)
        baselines = {}
        if args.policy_hours > 0:
            pols = [f.result() for f in pol]
            print("\n| policy | episodes | hold time (s), mean ± 95% CI over seeds | cycles/s |")
            print("|---|---|---|---|")
            for name in ("hand_coded", "random"):
                rows = [r for r in pols if r["policy"] == name]
                m, ci, _ = curve_stats.sample_mean_ci([r["mean_hold_s"] for r in rows])
                baselines[name] = m
                print(f"| {name} | {sum(r['episodes'] for r in rows)} | {fmt_ci(m, ci)} | "
                      f"{np.mean([r['cycles_per_s'] for r in rows]):.0f} |")
            (out / "policies.json").parent.mkdir(parents=True, exist_ok=True)
            (out / "policies.json").write_text(json.dumps(pols, indent=2))
        elif (out / "policies.json").exists():
            pols = json.loads((out / "policies.json").read_text())
            for name in ("hand_coded", "random"):
                baselines[name] = float(np.mean([r["mean_hold_s"] for r in pols
                                                 if r["policy"] == name]))
    for rep, hours in reps:
        dirs = sorted((out / f"{rep}{tag}").glob("seed_*"))
        curves = [read_curve(d / "curve.csv") for d in dirs]
        sums = [json.loads((d / "summary.json").read_text()) for d in dirs]
        total = min(h.max() for h, _ in curves)
        block = args.block_hours or max(round(total / 15, 1), 0.1)
        s = curve_stats.mean_ci(curve_stats.resample(curves, block,
                                                     curve_stats.n_blocks(total, block)))
        mean, ci = s.mean, s.half_width
        print(f"\n### {rep}{tag}: {len(dirs)} seeds, {total:.1f} sim hours each "
              f"(block = {block:g} h)\n")
        print("| block end (sim h) | hold time (s), mean ± 95% CI |")
        print("|---|---|")
        for i, (m_, c_) in enumerate(zip(mean, ci)):
            print(f"| {(i + 1) * block:.1f} | {fmt_ci(m_, c_)} |")
        thr = [s["hours_per_wall_minute"] for s in sums]
        wall = [s["wall_s"] for s in sums]
        print(f"\nthroughput: {np.mean(thr):.1f} sim h / wall min (per process; seeds "
              f"{min(thr):.1f}-{max(thr):.1f}), {np.mean(wall):.0f} s wall per run; "
              f"= {np.mean(thr) * CYCLES_PER_HOUR / 60:.0f} cycles/s")
        img = plot_curves({f"{rep}{tag}": [d / "curve.csv" for d in dirs]},
                          Path(args.img) / f"learners_{rep}{tag}.png", block,
                          {k.replace("_", "-"): v for k, v in baselines.items()},
                          f"3v2 20x20, independent {rep} keepers" if not args.shared
                          else f"3v2 20x20, shared {rep} learner")
        print(f"plot: {img}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
