"""Batched games: same per-game semantics as KeepawayGame, bit for bit, serial or parallel."""

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, TaskConfig, make_policy
from keepaway_sim import layout as L
from keepaway_sim.batched import BatchedGames, run_episodes


def single_game_trace(task, seed, cycles, policy="hand_coded"):
    game = KeepawayGame(task, seed=seed)
    pol = make_policy(policy, task)
    ends = []
    for _ in range(cycles):
        r = game.step({k: pol(game.state(k)) for k in game.deciding_keepers()})
        if r.done:
            ends.append((r.cycle, L.END_REASONS.index(r.end_reason)))
            game.reset()
    return game.positions(), ends


@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3)])
@pytest.mark.parametrize("parallel", [False, True])
def test_batched_run_matches_single_games(task, parallel):
    cycles = 700  # crosses a noise-buffer refill (512 cycles) and several episodes
    games = BatchedGames(task, 3, seed=5, parallel=parallel, block_cycles=512)
    rec = games.run("hand_coded", cycles)
    for b in range(3):
        pos, ends = single_game_trace(task, (5, b), cycles)
        assert np.array_equal(games.positions()[b], pos)
        mine = [(int(c), int(r)) for g, c, r in zip(rec.game, rec.cycles, rec.end_reason)
                if g == b]
        assert mine == ends and len(ends) >= 2


def test_batched_step_with_outside_actions_matches_kernel_policy():
    task = TaskConfig()
    a = BatchedGames(task, 4, seed=2)
    b = BatchedGames(task, 4, seed=2)
    pol = make_policy("hand_coded", task)
    lengths = []
    for _ in range(300):
        states = a.states()
        due = a.deciding()
        acts = np.where(due, np.array([[pol(states[g, k]) for k in range(3)]
                                       for g in range(4)]), -1)
        res = a.step(acts)
        assert not res.defaulted.any()
        lengths += list(res.episode_cycles[res.done])
    rec = b.run("hand_coded", 300)
    assert np.array_equal(a.positions(), b.positions())
    assert sorted(lengths) == sorted(rec.cycles.tolist())


def test_batched_step_defaults_and_final_rewards():
    games = BatchedGames(TaskConfig(), 2, seed=0)
    seen_done = False
    for _ in range(400):
        due = games.deciding()
        res = games.step(None)
        assert np.array_equal(res.defaulted, due)
        if res.done.any():
            seen_done = True
            g = int(np.nonzero(res.done)[0][0])
            assert res.final_reward[g].max() <= res.episode_cycles[g]
            assert games.cycles[g] == 0  # already reset
    assert seen_done


def test_batched_rejects_bad_input():
    with pytest.raises(ValueError, match="n_games must be an integer >= 1"):
        BatchedGames(TaskConfig(), 0)
    games = BatchedGames(TaskConfig(), 2)
    with pytest.raises(ValueError, match=r"actions must have shape \(2, 3\)"):
        games.step(np.zeros((3, 3), dtype=int))
    with pytest.raises(ValueError, match="unknown policy 'best'"):
        games.run("best", 10)
    with pytest.raises(ValueError, match="n_episodes must be an integer >= 1"):
        run_episodes(TaskConfig(), "random", 0)


def test_run_episodes_is_reproducible_and_seed_dependent():
    a = run_episodes(TaskConfig(), "random", 60, seed=1, n_games=4)
    b = run_episodes(TaskConfig(), "random", 60, seed=1, n_games=4)
    c = run_episodes(TaskConfig(), "random", 60, seed=2, n_games=4)
    assert a.cycles.shape == (60,)
    assert np.array_equal(a.cycles, b.cycles) and np.array_equal(a.game, b.game)
    assert not np.array_equal(a.cycles, c.cycles)
    assert set(np.unique(a.end_reason)) <= {L.END_BALL_OUT, L.END_TAKEN}


def test_batch_seeds_give_distinct_games_and_match_single_games():
    from keepaway_sim.batched import game_seed

    assert game_seed(3, 1) == (3, 1) and game_seed((3, 4), 2) == (3, 4, 2)
    games = BatchedGames(TaskConfig(), 3, seed=(7, 1))
    pos = games.positions()
    assert not np.array_equal(pos[0], pos[1]) and not np.array_equal(pos[1], pos[2])
    single = KeepawayGame(TaskConfig(), seed=(7, 1, 2))
    assert np.array_equal(single.positions(), pos[2])
    with pytest.raises(ValueError, match="seed must be a non-negative int"):
        BatchedGames(TaskConfig(), 2, seed=-3)


def test_game_seeds_replace_the_batch_seeds():
    a = BatchedGames(TaskConfig(), 2, seed=(7, 1))
    b = BatchedGames(TaskConfig(), 2, game_seeds=[(7, 1, 0), (7, 1, 1)])
    c = BatchedGames(TaskConfig(), 2, game_seeds=[(7, 1, 1), (7, 1, 0)])
    for _ in range(50):
        a.step(None), b.step(None), c.step(None)
    assert np.array_equal(a.positions(), b.positions())
    assert np.array_equal(a.positions()[::-1], c.positions())
    with pytest.raises(ValueError, match="need 2 game_seeds, got 1"):
        BatchedGames(TaskConfig(), 2, game_seeds=[(1, 2)])


def linear_table(weights, biases):
    """NetworkTable of one-layer identity networks: output o = bias[o] + sum_j x[j] W[o, j]."""
    from keepaway_sim.ffnet import ACTIVATIONS, NetworkTable
    n_out, n_in = weights[0].shape
    es, node, act, bias, resp, ls, src, w = [0], [], [], [], [], [0], [], []
    for wq, bq in zip(weights, biases):
        for o in range(n_out):
            src += list(range(n_in))
            w += list(wq[o])
            ls.append(len(src))
            node.append(n_in + o)
            act.append(ACTIVATIONS["identity"])
            bias.append(bq[o])
            resp.append(1.0)
        es.append(len(node))
    i, f = np.int64, np.float64
    return NetworkTable(n_in, n_out, n_in + n_out, np.array(es, i), np.array(node, i),
                        np.array(act, i), np.array(bias, f), np.array(resp, f), np.array(ls, i),
                        np.array(src, i), np.array(w, f))


def linear_action(wq, bq, x):
    out = [float(bq[o]) + sum([float(v) * float(c) for v, c in zip(x, wq[o])])
           for o in range(len(bq))]
    return int(np.argmax(out))


@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3)])
def test_play_networks_matches_stepping_with_the_networks_actions(task):
    """Networks played inside the kernel = BatchedGames.step with the same argmax actions, and
    a game stops being stepped once its episodes are played (1 and 2 threads alike)."""
    import numba

    rng = np.random.default_rng(0)
    n, s = task.n_keepers, task.n_state_vars
    weights = [rng.normal(size=(n, s)) for _ in range(3)]
    biases = [rng.normal(size=n) for _ in range(3)]
    table = linear_table(weights, biases)
    nets = np.array([[0] * n, [1] * n, list(range(n)) if n <= 3 else [2, 0, 1, 2]])
    scales = np.tile(np.linspace(10.0, 180.0, s), (n, 1))
    runs = []
    for threads in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
        before = numba.get_num_threads()
        numba.set_num_threads(threads)
        try:
            games = BatchedGames(task, 3, seed=4, block_cycles=64)  # several refills
            runs.append(games.play_networks(table, nets, scales, 4) + (games.positions(),))
        finally:
            numba.set_num_threads(before)
    lengths, stepped, _ = runs[0]
    assert all(np.array_equal(a, b) for a, b in zip(runs[0], runs[1]))
    np.testing.assert_array_equal(stepped, lengths.sum(axis=1))
    ref = BatchedGames(task, 3, seed=4)
    ended = [[] for _ in range(3)]
    while min(len(e) for e in ended) < 4:
        states, due = ref.states(), ref.deciding()
        acts = np.full((3, n), -1)
        for b, k in np.argwhere(due):
            q = nets[b, k]
            acts[b, k] = linear_action(weights[q], biases[q], states[b, k] / scales[k])
        res = ref.step(acts)
        for b in np.flatnonzero(res.done):
            ended[b].append(int(res.episode_cycles[b]))
    assert [e[:4] for e in ended] == lengths.tolist()
    assert len(set(lengths.ravel().tolist())) > 3
    with pytest.raises(ValueError, match="nets must be"):
        BatchedGames(task, 3).play_networks(table, nets[:2], scales, 1)
