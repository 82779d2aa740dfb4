"""NEAT policy search: genome -> action, generations advancing with episodes, offline fitness."""

import numpy as np
import pytest

from keeper_agents.representations import make_representation
from keeper_agents.representations.neat_policy import genome_from_json, genome_to_json

SMALL = {"pop_size": 6, "episodes_per_genome": 2}


def hand_genome(weight_to_output: dict[int, float]):
    """Inputs -1..-13, outputs 0..2 (tanh, no bias); input 1 (dist K1-C) -> given outputs."""
    nodes = [[k, 0.0, 1.0, "tanh", "sum", 1.0] for k in range(3)]
    conns = [[-1, out, w, True, i + 1] for i, (out, w) in enumerate(weight_to_output.items())]
    return genome_from_json({"key": 1, "fitness": None, "nodes": nodes, "connections": conns})


def test_genome_maps_a_state_to_the_expected_action(task, states):
    rep = make_representation("neat", task, SMALL, seed=0)
    policy = rep.policy(hand_genome({2: 3.0, 1: -3.0}))
    s = states[:4].copy()
    s[:, 0] = [10.0, 1.0, 15.0, 5.0]  # positive input: output 2 highest
    assert policy(s).tolist() == [2, 2, 2, 2]
    s[:, 0] = 0.0  # all outputs tanh(0) = 0: ties go to the lowest index
    assert policy(s).tolist() == [0, 0, 0, 0]
    assert genome_to_json(genome_from_json(genome_to_json(hand_genome({0: 1.0})))) == \
        genome_to_json(hand_genome({0: 1.0}))


def test_population_advances_after_the_configured_evaluations(task, states):
    rep = make_representation("neat", task, SMALL, seed=0)
    first = sorted(rep.population.population)
    durations = []
    for i in range(6 * 2 - 1):
        rep.act(states[i])
        d = 50 + 10 * i
        durations.append(d)
        rep.end_episode(d)
    assert rep.generation == 0
    # genome j played episodes 2j and 2j+1: fitness = mean hold time in seconds
    g0 = rep.population.population[first[0]]
    assert g0.fitness == pytest.approx(0.1 * (durations[0] + durations[1]) / 2)
    rep.end_episode(200)
    assert rep.generation == 1
    assert rep.champion().fitness == pytest.approx(0.1 * (durations[10] + 200) / 2)
    assert sorted(rep.population.population) != first


def test_evaluation_mode_plays_the_champion_and_does_not_count(task, states):
    rep = make_representation("neat", task, SMALL, seed=0)
    for i in range(12):
        rep.end_episode(10 * i)
    rep.explore = False
    champ = rep.policy(rep.champion())(states[:20])
    assert [rep.act(s) for s in states[:20]] == champ.tolist()
    rep.end_episode(100)
    assert rep.episodes_done == 0 and rep.generation == 1


def test_offline_fitness_evolves_toward_recorded_actions(task, states):
    rep = make_representation("neat", task, {"pop_size": 20}, seed=1)
    target = (states[:, 0] > 10).astype(int) * 2  # a simple known policy

    def matches(policy):
        return float(np.sum(policy(states) == target))
    start = max(matches(rep.policy(g)) for g in rep.population.population.values())
    best = rep.evolve_offline(matches, generations=8)
    assert rep.generation == 8
    assert best > start + 10  # fitness = matched actions rises over the generations


def test_runs_are_reproducible_and_isolated_from_global_random(task, states):
    import random

    def run(seed):
        random.seed(99)  # global random must not matter
        rep = make_representation("neat", task, SMALL, seed=seed)
        for i in range(30):
            rep.end_episode(i * 7 % 50)
        return [genome_to_json(g) for g in rep.population.population.values()]
    assert run(4) == run(4)
    assert run(4) != run(5)


def _reference_actions(rep, genome, states):
    """The old path: neat-python's own FeedForwardNetwork.activate, one row at a time."""
    net = rep.network(genome)
    rows = states / rep.input_scale
    return np.array([int(np.argmax(net.activate(row.tolist()))) for row in rows])


@pytest.mark.parametrize("activation", ["tanh", "sigmoid", "relu"])
def test_batch_network_equals_neat_activate(task, activation):
    from keeper_agents.representations.neat_batch import BatchNetwork
    rep = make_representation("neat", task, {"pop_size": 10, "num_hidden": 2,
                                             "activation": activation, "node_add_prob": 0.9,
                                             "conn_add_prob": 0.9}, seed=1)
    rng = np.random.default_rng(0)
    x = rng.uniform(-2.0, 2.0, size=(300, task.n_state_vars))
    rep.evolve_offline(lambda policy: float(rng.random()), 3)  # mutate: hidden nodes, links
    genomes = list(rep.population.population.values())
    assert any(len(g.nodes) > task.n_actions + 2 for g in genomes)
    for g in genomes:
        net = rep.network(g)
        expect = np.array([net.activate(row.tolist()) for row in x])
        got = BatchNetwork(net).activate_many(x)
        np.testing.assert_allclose(got, expect, rtol=1e-13, atol=1e-15)
        assert np.array_equal(np.argmax(got, axis=1), np.argmax(expect, axis=1))


def test_offline_evolution_agrees_with_the_per_row_path(task, monkeypatch):
    from keeper_agents.representations.neat_policy import NeatPolicy
    rng = np.random.default_rng(4)
    states = rng.uniform(0, 15, size=(400, task.n_state_vars))
    actions = (states[:, 0] > 7).astype(int) + (states[:, 1] > 10)
    runs = []
    for batched in (True, False):
        if not batched:
            monkeypatch.setattr(NeatPolicy, "policy", lambda self, genome: (
                lambda xs: _reference_actions(self, genome, xs)))
        rep = make_representation("neat", task, {"pop_size": 12}, seed=3)
        seen = []
        best = rep.evolve_offline(lambda policy: seen.append(np.sum(policy(states) == actions))
                                  or float(seen[-1]), 4)
        runs.append((seen, best, genome_to_json(rep.champion())))
    assert runs[0] == runs[1] and runs[0][1] > 0


def test_online_evolution_after_offline_forgets_the_offline_fitness(task, states):
    """ORT 2b hand-over: the offline champion (fitness = matched actions, here 500 and up) must
    not stay the best genome, nor its scale the species' stagnation history, once on-line
    evaluation (fitness = mean hold time, s) starts."""
    rep = make_representation("neat", task, SMALL, seed=2)
    counts = iter(range(500, 10_000))
    rep.evolve_offline(lambda policy: float(next(counts)), generations=3)
    offline_champion = rep.champion()
    assert offline_champion.fitness >= 500 and rep.fitness_scale == "offline"
    rep.explore = False  # greedy play right after transfer: the imitation champion
    assert rep.policy(rep.champion())(states[:5]).tolist() == [rep.act(s) for s in states[:5]]
    rep.explore = True
    genomes = dict(rep.population.population)  # generation 3, evaluated on-line below
    for i in range(SMALL["pop_size"] * SMALL["episodes_per_genome"]):
        rep.end_episode(30 + 7 * i)
        if i == 0:
            assert rep.fitness_scale == "online" and rep.champion() is None
    assert rep.generation == 4
    online = [g.fitness for g in genomes.values()]
    assert all(f < 20 for f in online)  # every genome of generation 3 has an on-line fitness
    champion = rep.champion()
    assert champion is not offline_champion and champion in genomes.values()
    assert champion.fitness == pytest.approx(max(online))
    for sp in rep.population.species.species.values():
        assert all(f < 20 for f in sp.fitness_history)  # only hold times (s)
    restored = make_representation("neat", task, SMALL, seed=2)
    restored.restore({}, rep.state_json())
    assert restored.fitness_scale == "online"
