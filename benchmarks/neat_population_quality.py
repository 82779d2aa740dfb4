"""NEAT's population against its champion: every genome's greedy hold time, generation by generation.

    .venv/bin/python benchmarks/neat_population_quality.py --seeds 5 --hours 100 --out runs/npq.jsonl

Why does NEAT level off near 10-11 s in the paper-scale scenario (docs/results.md)? Because the
population holds no better policies, or because selection on a 5-episode fitness cannot find
and keep them? For each variant (NeatParams overrides) and seed, NEAT from scratch (3v2,
population-parallel, one population shared by the keepers) evolves for --hours. At the first
generation after every --every-hours of training, each genome of that generation plays
--episodes greedy episodes on games of its own (an estimate of its quality; not training time);
the genome that scored best there plays --recheck fresh episodes (so "population best" is not
the maximum of 100 noisy estimates), and so does the champion. Printed per window of training hours, means over seeds with 95 % t intervals: the
population's best and mean, the champion's (the highest-fitness genome's) hold time and its
fitness, the share of checkpoints whose population best survives into the next generation, and
the number of species. One JSON object per checkpoint goes to --out (never overwritten).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

VARIANTS = {
    "default": {},
    "episodes_25": {"episodes_per_genome": 25},
    "compatibility_1": {"compatibility_threshold": 1.0},
    "elitism_10": {"elitism": 10},
    "weight_power_0.1": {"weight_mutate_power": 0.1},
    "elitism_10_episodes_25": {"elitism": 10, "episodes_per_genome": 25},
}
"""the runs of docs/results.md's "Why NEAT levels off" (NeatParams overrides)"""


def _quality(task, rep, genomes, episodes: int, seed: tuple) -> np.ndarray:
    """Mean greedy hold time (s) of each genome over `episodes` episodes (4 games each)."""
    from keeper_agents.neat_generations import play_networks
    per_game = -(-episodes // 4)
    out = []
    for j, g in enumerate(genomes):
        row = [rep.network(g)] * task.n_keepers
        cycles, _ = play_networks(task, [row] * 4, [rep.input_scale] * task.n_keepers,
                                  (*seed, j), per_game)
        out.append(0.1 * np.mean([c for eps in cycles for c in eps][:episodes]))
    return np.array(out)


def run_one(job) -> list[dict]:
    """One variant x seed: NEAT from scratch with a checkpoint every `every_h` training hours."""
    import neat
    from keepaway_sim import TaskConfig
    from keeper_agents.neat_generations import train_generations
    from keeper_agents.representations.neat_policy import NeatParams, NeatPolicy
    variant, overrides, seed, hours, every_h, episodes, recheck = job
    task = TaskConfig.from_name("3v2")
    rep = NeatPolicy(task, NeatParams(**overrides), seed=seed)
    pending: dict = {"trained_h": 0.0, "next_h": 0.0}
    rows: list[dict] = []

    class Checkpoints(neat.reporting.BaseReporter):
        def post_evaluate(self, config, population, species, best):
            gen = rep.generation
            if "best_key" in pending:  # did the last checkpoint's population best survive?
                rows[-1]["best_survived"] = pending.pop("best_key") in population
            if pending["trained_h"] < pending["next_h"]:
                return
            pending["next_h"] += every_h
            genomes = list(population.values())
            fitness = np.array([g.fitness for g in genomes])
            quality = _quality(task, rep, genomes, episodes, (seed, 7, gen))
            top = int(np.argmax(quality))
            champ = genomes[int(np.argmax(fitness))]  # neat-python's choice: first maximum
            again, champ_q = _quality(task, rep, [genomes[top], champ], recheck, (seed, 8, gen))
            rows.append(dict(variant=variant, seed=seed, generation=gen,
                             population_best_s=float(again), population_mean_s=float(quality.mean()),
                             champion_s=float(champ_q), champion_fitness_s=float(champ.fitness),
                             fitness_quality_corr=float(np.corrcoef(fitness, quality)[0, 1]),
                             species=len(species.species)))
            pending["best_key"] = genomes[top].key
            pending["row"] = rows[-1]

    rep.population.add_reporter(Checkpoints())

    def note_hours(h, _reps):
        pending["trained_h"] = float(h)
        if "row" in pending:
            pending.pop("row")["hours"] = round(float(h), 3)
    train_generations(task, [rep], hours, seed, after_generation=note_hours)
    return [r for r in rows if "hours" in r]


def summarise(rows: list[dict], window_h: float) -> list[str]:
    """A table per variant: window means over seeds with 95 % t half-widths."""
    from keepaway_sim.curve_stats import sample_mean_ci
    lines = ["| variant | hours | population best (s) | champion (s) | champion's fitness (s) "
             "| population mean (s) | best survives | species | seeds |",
             "|---|---|---|---|---|---|---|---|---|"]
    for variant in dict.fromkeys(r["variant"] for r in rows):
        vr = [r for r in rows if r["variant"] == variant]
        top = max(r["hours"] for r in vr)
        for w in range(int(np.ceil(top / window_h))):
            lo, hi = w * window_h, (w + 1) * window_h
            cells = []
            for key in ("population_best_s", "champion_s", "champion_fitness_s",
                        "population_mean_s", "best_survived", "species"):
                per_seed = [np.mean([float(r[key]) for r in vr
                                     if r["seed"] == s and lo < r["hours"] <= hi and key in r]
                                    or [np.nan]) for s in sorted({r["seed"] for r in vr})]
                m, h, n = sample_mean_ci(np.array(per_seed, dtype=float))
                cells.append(f"{m:.2f} +- {h:.2f}" if key.endswith("_s") else f"{m:.2f}")
            lines.append(f"| {variant} | ({lo:g}, {hi:g}] | " + " | ".join(cells) + f" | {n} |")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", default=",".join(VARIANTS),
                    help=f"comma-separated, of {', '.join(VARIANTS)}")
    ap.add_argument("--seeds", type=int, default=5, help="seeds 0..N-1 per variant")
    ap.add_argument("--hours", type=float, default=100.0, help="simulated training hours")
    ap.add_argument("--every-hours", type=float, default=10.0,
                    help="training hours between checkpoints")
    ap.add_argument("--episodes", type=int, default=40, help="greedy episodes per genome")
    ap.add_argument("--recheck", type=int, default=200,
                    help="fresh episodes for the population's best and the champion")
    ap.add_argument("--window", type=float, default=25.0, help="hours per table row")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, required=True, help="JSON lines (must not exist)")
    a = ap.parse_args()
    names = [v for v in a.variants.split(",") if v]
    bad = [v for v in names if v not in VARIANTS]
    if bad or a.seeds < 2 or a.hours <= 0 or a.every_hours <= 0 or min(a.episodes, a.recheck, a.workers) < 1:
        sys.exit(f"neat_population_quality: bad arguments (unknown variants {bad}, or seeds < 2,"
                 f" hours or every-hours <= 0, episodes/recheck/workers < 1)")
    if a.out.exists():
        sys.exit(f"neat_population_quality: {a.out} exists (choose another --out)")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    jobs = [(v, VARIANTS[v], s, a.hours, a.every_hours, a.episodes, a.recheck) for v in names
            for s in range(a.seeds)]
    t0, c0 = time.time(), os.times()
    rows: list[dict] = []
    with ProcessPoolExecutor(a.workers, mp_context=multiprocessing.get_context("spawn")) as ex, \
            a.out.open("x") as f:
        for done in ex.map(run_one, jobs):
            for r in done:
                f.write(json.dumps(r) + "\n")
            f.flush()
            rows += done
    c1 = os.times()
    print(f"# {platform.node()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; "
          f"{len(jobs)} runs in {time.time() - t0:.0f} s wall, "
          f"{c1.children_user + c1.children_system - c0.children_user - c0.children_system:.0f} "
          f"CPU s (workers)")
    print("\n".join(summarise(rows, a.window)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
