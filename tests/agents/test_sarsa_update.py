"""Sarsa on hand-made transitions: exactly the expected weights change by the expected amount."""

import numpy as np
import pytest

from keeper_agents.representations import make_representation


def changed(before, after):
    return np.flatnonzero(before != after)


def test_cmac_sarsa_update_changes_exactly_the_active_weights(task, states):
    rep = make_representation("cmac", task, {"table_size": 2 ** 24}, seed=0)
    s, s2 = states[0], states[1]
    idx = rep.active_weights(s, 1)
    assert len(np.unique(idx)) == 416  # no collision in this big table
    w0 = rep.weights.copy()
    rep.learn(s, 1, 5, s2, 0)  # all weights 0: delta = 5 + 0 - 0
    assert changed(w0, rep.weights).tolist() == sorted(idx.tolist())
    np.testing.assert_allclose(rep.weights[idx], 0.125 * 5)
    # Q is the mean of the active weights: the published sum rule with alpha / 416 per tile
    assert rep.q_values(s)[1] == pytest.approx(0.125 * 5)
    assert rep.q_values(s)[0] == 0.0
    # terminal update: delta = r - Q(s, a)
    w1 = rep.weights.copy()
    rep.learn(s, 1, 2, None, None)
    np.testing.assert_allclose(rep.weights[idx] - w1[idx], 0.125 * (2 - 0.625))
    assert changed(w1, rep.weights).tolist() == sorted(idx.tolist())


def test_next_state_value_enters_the_target(task, states):
    rep = make_representation("cmac", task, {"table_size": 2 ** 24, "alpha": 0.5}, seed=0)
    s, s2 = states[3], states[4]
    rep.update_toward(s2, 2, 8.0)  # Q(s2, 2) = 0.5 * 8 = 4
    assert rep.q_values(s2)[2] == pytest.approx(4.0)
    rep.learn(s, 0, 3, s2, 2)  # delta = 3 + 4 - 0
    assert rep.q_values(s)[0] == pytest.approx(0.5 * 7)


def test_replacing_traces_update_the_previous_state_again(task, states):
    rep = make_representation("cmac", task, {"table_size": 2 ** 24, "lambda_": 0.5}, seed=0)
    s0, s1, s2 = states[5], states[6], states[7]
    rep.learn(s0, 0, 4, s1, 0)  # delta 4 on s0 tiles
    w = rep.weights.copy()
    q_s1, q_s2 = rep.q_values(s1)[0], rep.q_values(s2)[1]
    rep.learn(s1, 0, 2, s2, 1)
    delta = 2 + q_s2 - q_s1
    only_s0 = np.setdiff1d(rep.active_weights(s0, 0), rep.active_weights(s1, 0))
    np.testing.assert_allclose(rep.weights[only_s0] - w[only_s0], 0.125 * delta * 0.5)


def test_rbf_update_scales_by_the_normalised_features(task, states):
    rep = make_representation("rbf", task, {"table_size": 2 ** 24}, seed=0)
    s = states[8]
    idx, coef, step = rep.features(s)
    rep.learn(s, 2, 10, None, None)
    np.testing.assert_allclose(rep.weights[idx[2]], 0.05 * 10 * step)
    assert changed(np.zeros_like(rep.weights), rep.weights).tolist() == sorted(idx[2].tolist())
    assert rep.q_values(s)[2] == pytest.approx(0.05 * 10 * np.sum(coef * step))


def test_cmac2d_exposes_used_and_unset_weights(task, states):
    rep = make_representation("cmac2d", task, {"pairs": [[0, 1], [2, 11]], "n_tilings": 4},
                              seed=0)
    s = states[9]
    used = rep.active_weights(s, 1)
    assert used.shape == (8,)
    assert sorted(rep.unset_weights(s, 1).tolist()) == sorted(set(used.tolist()))
    rep.set_weights(used[:3], 2.0)
    assert sorted(rep.unset_weights(s, 1).tolist()) == sorted(set(used[3:].tolist()))
    rep.learn(s, 1, 1, None, None)
    assert rep.unset_weights(s, 1).size == 0 and rep.unset_weights(s, 0).size == 8


def test_fill_hook_sets_unset_weights_before_use(task, states):
    source = make_representation("cmac", task, seed=0)
    for i in range(20):
        source.learn(states[i], i % 3, 10 + i, None, None)
    pairs = [[0, 1], [2, 3], [11, 12], [5, 9]]  # few weights: no hash collision between actions
    target = make_representation("cmac2d", task, {"n_tilings": 8, "pairs": pairs}, seed=0)
    target.set_fill_hook(lambda st, a: float(source.q_values(st)[a]))
    s = states[3]
    np.testing.assert_allclose(target.q_values(s), source.q_values(s))
    assert target.unset_weights(s, 0).size == 0
    untouched = target.active_weights(s + 50.0, 0)  # a state sharing no tile with s
    assert not target.is_set[untouched].any()


def test_epsilon_greedy_picks_argmax_and_breaks_ties_at_random(task, states):
    rep = make_representation("cmac", task, {"epsilon": 0.0}, seed=0)
    s = states[0]
    assert {rep.act(s) for _ in range(60)} == {0, 1, 2}  # all Q = 0: random ties
    rep.update_toward(s, 2, 5.0)
    assert {rep.act(s) for _ in range(30)} == {2}
    explorer = make_representation("cmac", task, {"epsilon": 1.0}, seed=0)
    explorer.update_toward(s, 2, 5.0)
    assert {explorer.act(s) for _ in range(60)} == {0, 1, 2}
    explorer.explore = False
    assert {explorer.act(s) for _ in range(30)} == {2}


def test_offline_training_fits_target_values(task, states):
    rep = make_representation("cmac", task, seed=0)
    targets = 50 + states[:50, 0]
    rmse = rep.train_toward(states[:50], np.zeros(50, dtype=int), targets, passes=30)
    assert rmse < 1.0
    with pytest.raises(ValueError, match="same length"):
        rep.train_toward(states[:3], [0, 1], [1.0, 2.0, 3.0])


def test_fast_decision_path_equals_act_then_learn(task, states):
    fast, slow = (make_representation("cmac", task, {"epsilon": 0.3}, seed=2) for _ in range(2))
    prev_f = prev_s = None
    for i, s in enumerate(states[:80]):
        if prev_f is None:
            a_f, a_s = fast.act(s), slow.act(s)
        else:
            a_f = fast.act_and_learn(states[i - 1], prev_f, i % 5, s)
            a_s = slow.act(s)
            slow.learn(states[i - 1], prev_s, i % 5, s, a_s)
        assert a_f == a_s
        prev_f, prev_s = a_f, a_s
    assert np.array_equal(fast.weights, slow.weights)


def test_direct_weight_writes_need_weights_changed(task, states):
    rep = make_representation("cmac", task, seed=0)
    s = states[10]
    assert rep.q_values(s)[0] == 0.0
    rep.weights[rep.active_weights(s, 0)] = 3.0
    assert rep.q_values(s)[0] == 0.0  # cached until told
    rep.weights_changed()
    assert rep.q_values(s)[0] == pytest.approx(3.0)
