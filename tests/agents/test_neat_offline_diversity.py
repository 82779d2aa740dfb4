"""benchmarks/neat_offline_diversity.py: its likeness measures read 1 for a population of
copies and less for a fresh one, and a trial is reproducible from the scenario's seed."""

import copy

import numpy as np
import pytest
from benchmark_script import load_benchmark, runner_trial

from keeper_agents.representations import make_representation
from keepaway_sim import TaskConfig


@pytest.fixture(scope="module")
def nod():
    return load_benchmark("neat_offline_diversity")


def states(n=200, seed=0):
    return np.random.default_rng(seed).uniform(0.0, 20.0, (n, 13))


def test_copies_are_alike_and_a_fresh_population_is_not(nod):
    rep = make_representation("neat", TaskConfig(), {"pop_size": 20}, seed=3)
    xs = states()
    acts = rep.policy(rep.population.population[min(rep.population.population)])(xs)
    fresh = nod.population_likeness(rep, xs, acts)
    assert fresh["genomes"] == 20 and fresh["pairwise_same_action"] < 0.9
    assert fresh["mean_genome_distance"] > 0.0
    one = rep.population.population[min(rep.population.population)]
    for k in rep.population.population:
        rep.population.population[k] = copy.deepcopy(one)
    same = nod.population_likeness(rep, xs, acts)
    assert same["median_same_as_champion"] == same["pairwise_same_action"] == 1.0
    assert same["median_matches_recorded"] == 1.0 and same["mean_genome_distance"] == 0.0


def test_a_quick_trial_is_reproducible_and_the_runners(nod):
    """The same row twice; its recording is the experiment runner's (same source and
    collection seeds: the same episodes); the measures in range."""
    a = nod.run_trial(str(nod.DEFAULT), 0, quick=True)
    assert a == nod.run_trial(str(nod.DEFAULT), 0, quick=True)
    _, recorded = runner_trial(str(nod.DEFAULT), "value_to_policy")
    assert a["source_episodes"] == len(recorded) > 0
    assert a["source_greedy_hold_s"] == float(np.mean(recorded))
    assert a["source_greedy_hold_s"] > 0 and 0.0 <= a["recorded_hold_share"] <= 1.0
    for which in ("fresh", "offline"):
        m = a[which]
        assert all(0.0 <= m[k] <= 1.0 for k in ("median_same_as_champion",
                                                 "pairwise_same_action",
                                                 "median_matches_recorded"))
        assert m["genomes"] == 10 and m["species"] >= 1
