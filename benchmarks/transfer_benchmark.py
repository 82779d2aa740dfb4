"""Transfer benchmark: offline training time and fit per method at 1,000 and 20,000 tuples, and
hold time right after transfer vs an untrained target vs the source, over several seeds.

Run from the repository root: `.venv/bin/python benchmarks/transfer_benchmark.py [--quick]`.
Prints a markdown table per measurement and writes the raw numbers as JSON (`--json`).
"""
from __future__ import annotations

import argparse
import json
import platform
import time
from dataclasses import dataclass, field

import numpy as np

from keepaway_sim import TaskConfig
from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.curve_stats import sample_mean_ci
from keeper_agents.representations import make_representation
from keeper_agents.trainer import TrainConfig, train
from transfer_tools.methods.registry import transfer
from transfer_tools.experience.collect import FixedPolicy, hold_time, play


@dataclass
class Case:
    """One transfer to measure."""

    label: str
    method: str
    source: str  # key of the source (trained representation or policy)
    target: str
    target_task: str = "3v2"
    target_params: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    params_20k: dict = field(default_factory=dict)  # overrides at 20,000 tuples


def cases(generations: int, generations_20k: int) -> list[Case]:
    return [
        Case("Alg. 1 cmac -> cmac2d", "complexify", "cmac", "cmac2d"),
        Case("2a cmac -> rbf", "value_to_value", "cmac", "rbf"),
        Case("2a cmac -> nn", "value_to_value", "cmac", "nn"),
        Case("2b rbf -> neat", "value_to_policy", "rbf", "neat",
             params={"generations": generations}, params_20k={"generations": generations_20k}),
        Case("2c hand_coded -> rbf", "policy_to_value", "hand_coded", "rbf"),
        Case("2d rbf 3v2 -> rbf 4v3", "task", "rbf", "rbf", "4v3"),
        Case("pol->pol hand_coded -> nn", "policy_to_policy", "hand_coded", "nn"),
        Case("task+rep cmac 3v2 -> rbf 4v3", "task_and_representation", "cmac", "rbf", "4v3"),
    ]


def train_sources(hours: float, seed: int) -> dict:
    """Trained 3v2 keepers (one representation each) per source name, and the benchmark policy."""
    task = TaskConfig()
    out = {"hand_coded": [FixedPolicy(task, "hand_coded", seed)]}
    for name in ("cmac", "rbf"):
        t0 = time.perf_counter()
        res = train(TrainConfig(representation=name, hours=hours, seed=seed))
        reps = res.representations
        for r in reps:
            r.explore = False
        print(f"trained {name} source {hours} sim h in {time.perf_counter() - t0:.0f} s: "
              f"last-200 hold {res.hold_time_s[-200:].mean():.2f} s", flush=True)
        out[name] = reps
    return out


def collect(sources: dict, n: int, seed: int) -> dict:
    """The final n tuples of keeper_0 acting greedily with its team (learning off)."""
    task = TaskConfig()
    out = {}
    for name, reps in sources.items():
        t0 = time.perf_counter()
        res = play(task, reps, seed=seed, rows=n, record=True, record_agents=["keeper_0"])
        out[name] = res.experience
        print(f"collected {len(res.experience)} tuples of {name} in "
              f"{time.perf_counter() - t0:.0f} s ({res.total_cycles / CYCLES_PER_HOUR:.2f} sim h)",
              flush=True)
    return out


def run_case(case: Case, exp, sources: dict, n: int, seed: int):
    task = TaskConfig.from_name(case.target_task)
    target = make_representation(case.target, task, case.target_params, seed)
    params = {**case.params, **(case.params_20k if n > 1000 else {})}
    source = sources[case.source][0] if case.method == "complexify" else None
    t0 = time.perf_counter()
    result = transfer(case.method, target, exp.select(np.arange(len(exp) - n, len(exp))),
                      source, params)
    return result, time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="tiny budgets (smoke run)")
    ap.add_argument("--source-hours", type=float, default=20.0, help="source training (sim h)")
    ap.add_argument("--seeds", type=int, default=3, help="seeds for the hold-time comparison")
    ap.add_argument("--episodes", type=int, default=50, help="evaluation episodes per seed")
    ap.add_argument("--generations", type=int, default=100, help="2b generations, 1,000 tuples")
    ap.add_argument("--generations-20k", type=int, default=5, help="2b generations, 20,000")
    ap.add_argument("--sizes", default="1000,20000", help="tuple counts")
    ap.add_argument("--only", help="comma-separated case labels prefixes to run")
    ap.add_argument("--json", default="benchmarks/transfer_results.json", help="raw results")
    args = ap.parse_args(argv)
    if args.quick:
        args.source_hours, args.seeds, args.episodes = 0.2, 1, 5
        args.generations, args.generations_20k, args.sizes = 2, 1, "200,400"
    sizes = [int(s) for s in args.sizes.split(",")]
    print(f"# transfer benchmark, {platform.node()} {platform.processor() or platform.machine()}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", flush=True)
    sources = train_sources(args.source_hours, seed=0)
    experience = collect(sources, max(sizes), seed=1)
    todo = cases(args.generations, args.generations_20k)
    if args.only:
        todo = [c for c in todo if any(c.label.startswith(p) for p in args.only.split(","))]
    rows, holds = [], []
    for case in todo:
        exp = experience[case.source]
        for n in sizes:
            result, secs = run_case(case, exp, sources, n, seed=0)
            fit = ", ".join(f"{k} {v:.3g}" for k, v in result.fit.items())
            rows.append({"case": case.label, "tuples": n, "seconds": secs, "fit": result.fit,
                         "examples": result.n_train})
            print(f"| {case.label} | {n} | {secs:.1f} | {fit} |", flush=True)
        n = sizes[0]
        after, untrained, source = [], [], []
        for seed in range(args.seeds):
            result, _ = run_case(case, exp, sources, n, seed)
            task = result.target.task
            after.append(hold_time(task, [result.target], args.episodes, seed=100 + seed))
            fresh = make_representation(case.target, task, case.target_params, seed)
            untrained.append(hold_time(task, [fresh], args.episodes, seed=100 + seed))
            source.append(hold_time(TaskConfig(), sources[case.source], args.episodes,
                                    seed=100 + seed))
        holds.append({"case": case.label, "tuples": n, "after": after,
                      "untrained": untrained, "source": source})
        print(f"| {case.label} | {_ci(after)} | {_ci(untrained)} | {_ci(source)} |", flush=True)
    with open(args.json, "w") as f:
        json.dump({"args": vars(args), "training": rows, "hold_time": holds}, f, indent=1)
    print("\n| case | tuples | offline s | fit |\n|---|---|---|---|")
    for r in rows:
        fit = ", ".join(f"{k} {v:.3g}" for k, v in r["fit"].items())
        print(f"| {r['case']} | {r['tuples']} | {r['seconds']:.1f} | {fit} |")
    print(f"\n| case | after transfer (s) | untrained target (s) | source (s) |  "
          f"(mean +- 95% t-CI over {args.seeds} seeds x {args.episodes} episodes, {sizes[0]} "
          f"tuples)\n|---|---|---|---|")
    for h in holds:
        print(f"| {h['case']} | {_ci(h['after'])} | {_ci(h['untrained'])} | {_ci(h['source'])} |")
    return 0


def _ci(values: list[float]) -> str:
    """mean +- 95% t-interval half-width over seeds (keepaway_sim.curve_stats)."""
    mean, half, _ = sample_mean_ci(values)
    return f"{mean:.2f} +- {half:.2f}"


if __name__ == "__main__":
    raise SystemExit(main())
