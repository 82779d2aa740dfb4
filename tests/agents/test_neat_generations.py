"""Population-parallel NEAT: the batched kernel evaluates a generation exactly as playing the
genomes one after another on KeepawayGame does (same seeds), shared and independent."""

import numpy as np
import pytest

from keeper_agents.neat_generations import assign_and_advance, play_generation, train_generations
from keeper_agents.representations import make_representation
from keeper_agents.representations.neat_policy import genome_to_json
from keeper_agents.trainer import TrainConfig, keeper_seeds, train
from keepaway_sim import TaskConfig

SMALL = {"pop_size": 5, "episodes_per_genome": 2}


def populations(task, shared, seed=3):
    n = 1 if shared else task.n_keepers
    return [make_representation("neat", task, SMALL, seed=seed + k) for k in range(n)]


def snapshot(reps):
    return [[genome_to_json(g) for _, g in sorted(r.population.population.items())]
            for r in reps]


@pytest.mark.parametrize("shared", [True, False])
def test_batched_generation_equals_serial_per_genome_play(shared):
    """In the kernel (1 or 2 numba threads), by the Python loop over BatchedGames.step, and
    game by game on KeepawayGame: the same episodes and populations."""
    import numba
    task = TaskConfig()
    runs = []
    before = numba.get_num_threads()
    for batched, kernel, threads in ((True, True, before), (True, True, 1), (True, False, 1),
                                     (False, True, 1)):
        reps = populations(task, shared)
        plays = []
        numba.set_num_threads(threads)
        try:
            for _ in range(3):
                play = play_generation(task, reps, seed=11, batched=batched, kernel=kernel)
                plays.append(play.cycles)
                if batched and kernel:  # no idle games: stepped cycles are training cycles
                    assert play.simulated_cycles == sum(sum(eps) for eps in play.cycles)
                assign_and_advance(reps, play)
        finally:
            numba.set_num_threads(before)
        runs.append((plays, snapshot(reps), [genome_to_json(r.champion()) for r in reps]))
    assert runs[0] == runs[1] == runs[2] == runs[3]
    plays = runs[0][0]
    assert all(len(eps) == 2 for gen in plays for eps in gen)  # 5 genomes x 2 episodes each
    assert len({c for gen in plays for eps in gen for c in eps}) > 5  # real, varied episodes


def test_fitness_is_the_mean_hold_time_and_generations_advance():
    task = TaskConfig()
    reps = populations(task, True)
    before = dict(reps[0].population.population)
    play = play_generation(task, reps, seed=2)
    assign_and_advance(reps, play)
    for key, eps in zip(sorted(before), play.cycles):
        assert before[key].fitness == pytest.approx(0.1 * np.mean(eps))
    assert reps[0].generation == 1
    assert reps[0].champion().fitness == pytest.approx(max(0.1 * np.mean(e) for e in play.cycles))


def test_training_counts_whole_generations_within_the_budget():
    task = TaskConfig()
    reps = populations(task, True)
    seen = []
    out = train_generations(task, reps, hours=0.05, seed=4,
                            after_generation=lambda h, r: seen.append((h, r[0].generation)))
    budget = 0.05 * 36_000
    assert out.total_cycles <= budget and out.generations == len(seen) >= 2
    assert np.all(np.diff(out.sim_hours) > 0) and out.sim_hours[-1] <= 0.05
    assert [g for _, g in seen] == list(range(1, out.generations + 1))
    assert out.stepped_cycles >= out.total_cycles
    # the trainer's population_parallel mode is this loop, with the trainer's seeds
    cfg = TrainConfig(representation="neat", hours=0.05, seed=4, params=SMALL, shared=True,
                      population_parallel=True)
    res = train(cfg)
    again = [make_representation("neat", task, SMALL, seed=keeper_seeds(4, 1)[0])]
    ref = train_generations(task, again, hours=0.05, seed=4)
    np.testing.assert_array_equal(res.hold_time_s, ref.hold_time_s)


def test_training_refuses_a_half_evaluated_generation():
    task = TaskConfig()
    reps = populations(task, True)
    reps[0].end_episode(30)
    with pytest.raises(ValueError, match="generation boundary"):
        train_generations(task, reps, hours=0.01, seed=0)


def test_champion_episodes_take_the_first_episodes_of_each_game():
    from keeper_agents.neat_generations import champion_episodes, play_networks
    task = TaskConfig()
    reps = populations(task, True)
    with pytest.raises(ValueError, match="no champion"):
        champion_episodes(task, reps, 4, (1, 2))
    assign_and_advance(reps, play_generation(task, reps, seed=2))
    holds, _ = champion_episodes(task, reps, 5, (1, 2), n_games=2)  # 2 games x 3, cut to 5
    net = reps[0].network(reps[0].champion())
    cycles, _ = play_networks(task, [[net] * 3] * 2, [reps[0].input_scale] * 3, (1, 2), 3)
    np.testing.assert_allclose(holds, 0.1 * np.array(cycles[0] + cycles[1][:2]))


def test_worker_processes_give_the_same_generations():
    """Chunks of 25 genomes (part of the game seeds) played in 2 processes or in this one."""
    task = TaskConfig()
    params = {"pop_size": 30, "episodes_per_genome": 1}
    runs = []
    for workers in (1, 2):
        reps = [make_representation("neat", task, params, seed=7)]
        out = train_generations(task, reps, hours=0.06, seed=5, workers=workers)
        runs.append((out.hold_time_s.tolist(), out.generations, snapshot(reps)))
    assert runs[0] == runs[1] and runs[0][1] >= 1


@pytest.mark.parametrize("activation", ["tanh", "sigmoid", "relu", "identity"])
def test_network_table_acts_as_activate_bit_for_bit(activation):
    """Evolved networks (hidden nodes, disabled links) in the kernel's flat table pick the
    same action as argmax(FeedForwardNetwork.activate) on random inputs."""
    from keeper_agents.representations.neat_batch import network_table
    from keepaway_sim.ffnet import network_argmax
    task = TaskConfig()
    rep = make_representation("neat", task, {"pop_size": 20, "activation": activation,
                                             "node_add_prob": 0.6, "conn_add_prob": 0.6},
                              seed=1)
    for g in range(4):  # mutations grow hidden nodes
        for key in rep.order:
            rep.population.population[key].fitness = float(key % 7)
        rep._advance(lambda genomes, config: None)
    nets = [rep.network(rep.population.population[k]) for k in rep.order]
    assert max(len(n.node_evals) for n in nets) > task.n_actions  # some hidden nodes
    table = network_table(nets)
    rng = np.random.default_rng(2)
    values = np.empty(table.n_slots)
    agree = 0
    for q, net in enumerate(nets):
        for x in rng.normal(scale=2.0, size=(30, task.n_state_vars)):
            want = int(np.argmax(net.activate(x.tolist())))
            got = network_argmax(q, x, values, table.n_outputs, *table.arrays)
            assert got == want
            agree += 1
    assert agree == 600


def test_networks_the_kernel_cannot_play_take_the_python_loop():
    """A `sin` population is not tabled; play_generation falls back to BatchedGames.step
    and still equals the serial reference."""
    from keeper_agents.representations.neat_batch import network_table
    task = TaskConfig()
    params = {"pop_size": 3, "episodes_per_genome": 1, "activation": "sin"}
    runs = []
    for batched in (True, False):
        reps = [make_representation("neat", task, params, seed=5)]
        nets = [reps[0].network(g) for g in reps[0].population.population.values()]
        assert network_table(nets) is None
        runs.append(play_generation(task, reps, seed=3, batched=batched).cycles)
    assert runs[0] == runs[1] and len(runs[0]) == 3
