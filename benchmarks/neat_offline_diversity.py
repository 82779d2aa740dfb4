"""How alike are the genomes ORT 2b's offline evolution leaves, against a fresh NEAT population?

    .venv/bin/python benchmarks/neat_offline_diversity.py --trials 5

docs/results.md ("Elitism 10 and 25 episodes per genome at the paper's horizons") found NEAT
started from the rbf imitation climbing more slowly than NEAT from scratch. For trials 0.. of a
value -> policy scenario (default: ort_value_policy_paper_el10_ep25.yaml), this runs a trial's
source training, recording and offline evolution with the experiment runner's phase functions
(transfer_tools.experiments.trials: the same seeds and calls), then compares the offline-evolved
population with a fresh one built with the target's parameters and seed: on the recorded states,
how often the median genome acts as the champion does (the fresh population's "champion": its
first genome), how often two random genomes act alike, how often a genome reproduces the
recorded action, neat-python's genome distance, and the number of species. Also printed: the
source's own greedy hold time over the recording's episodes. One JSON object per trial goes to
--out if given (never overwritten).
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

DEFAULT = (Path(__file__).resolve().parents[1] / "transfer_tools" / "experiments" / "scenarios"
           / "paper_scale" / "ort_value_policy_paper_el10_ep25.yaml")


def population_likeness(rep, states: np.ndarray, actions: np.ndarray, pairs: int = 2000,
                        seed: int = 0) -> dict:
    """Behavioural and structural likeness of a NeatPolicy's current population on `states`."""
    genomes = [rep.population.population[k] for k in sorted(rep.population.population)]
    acts = np.array([rep.policy(g)(states) for g in genomes])  # (genomes, states)
    champion = rep.champion() if rep.champion() is not None else genomes[0]
    reference = rep.policy(champion)(states)
    rng = np.random.default_rng(seed)
    i, j = rng.integers(0, len(genomes), (2, pairs))
    i, j = i[i != j], j[i != j]
    cfg = rep.config.genome_config
    return {"genomes": len(genomes), "species": len(rep.population.species.species),
            "median_same_as_champion": float(np.median((acts == reference).mean(axis=1))),
            "pairwise_same_action": float((acts[i] == acts[j]).mean()),
            "median_matches_recorded": float(np.median((acts == actions).mean(axis=1))),
            "mean_genome_distance": float(np.mean([genomes[a].distance(genomes[b], cfg)
                                                   for a, b in zip(i[:300], j[:300])]))}


def run_trial(scenario_path: str, trial: int, quick: bool = False) -> dict:
    """One trial's source, recording and offline evolution (the runner's phases), measured."""
    from keeper_agents.representations import make_representation
    from transfer_tools.experiments import trials as T
    from transfer_tools.experiments.config import load
    from transfer_tools.methods.value_to_policy import action_examples
    sc = load(scenario_path, quick=quick)
    arm = next(a for a in sc.arms if a.method == "value_to_policy")
    seed = T.trial_seed(sc.seed, trial)
    sources, _ = T.train_source(arm, seed)
    experience, collect = T.record_tuples(arm, sources, seed)
    states, actions = action_examples(experience)
    fresh = make_representation("neat", T.learner_task(arm.target), dict(arm.target.params),
                                seed=T.target_keeper_seeds(arm, seed)[0])
    offline, _ = T.transfer_to_target(arm, sources, experience, seed)
    return {"scenario": sc.name, "trial": trial,
            "source_greedy_hold_s": float(np.mean(collect.holds)),
            "source_episodes": int(len(collect.holds)),
            "recorded_hold_share": float(np.mean(actions == 0)),
            "fresh": population_likeness(fresh, states, actions),
            "offline": population_likeness(offline[0], states, actions)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default=str(DEFAULT), help="a value -> policy scenario YAML")
    p.add_argument("--trials", type=int, default=5)
    p.add_argument("--quick", action="store_true", help="the scenario's small variant")
    p.add_argument("--out", help="JSON-lines file for the rows (must not exist)")
    args = p.parse_args(argv)
    if args.trials < 1:
        p.error(f"--trials: expected at least 1, got {args.trials}")
    if args.out and Path(args.out).exists():
        p.error(f"--out: {args.out} exists (not overwritten)")
    print(f"{platform.machine()}, Python {platform.python_version()}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", flush=True)
    rows = []
    keys = ("median_same_as_champion", "pairwise_same_action", "median_matches_recorded",
            "mean_genome_distance", "species")
    print("| trial | source greedy hold (s) | population | " + " | ".join(keys) + " |")
    print("|---|---|---|" + "---|" * len(keys))
    for t in range(args.trials):
        row = run_trial(args.scenario, t, args.quick)
        rows.append(row)
        for which in ("fresh", "offline"):
            m = row[which]
            print(f"| {t} | {row['source_greedy_hold_s']:.2f} | {which} | "
                  + " | ".join(f"{m[k]:.3f}" if isinstance(m[k], float) else str(m[k])
                               for k in keys) + " |", flush=True)
    for which in ("fresh", "offline"):
        vals = {k: np.mean([r[which][k] for r in rows]) for k in keys}
        print(f"mean over {len(rows)} trials, {which}: "
              + ", ".join(f"{k} {v:.3f}" for k, v in vals.items()))
    if args.out:
        with open(args.out, "x") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
