"""Algorithm 1: the target reproduces the source where its weights are fresh; others stay unset."""
from __future__ import annotations

import numpy as np
import pytest

from keepaway_sim import TaskConfig
from keeper_agents.representations import make_representation
from keeper_agents.smdp_keeper import SmdpKeeper
from transfer_tools.methods.complexification import complexified, complexify, detach
from transfer_tools.errors import TransferError

TASK = TaskConfig()
WIDTHS = np.array([2, 2, 3, 2, 3, 2, 3, 3, 3, 4, 4, 10, 10], dtype=float)


@pytest.fixture
def source():
    """A cmac whose weights were learned toward arbitrary targets (not all equal)."""
    rng = np.random.default_rng(5)
    src = make_representation("cmac", TASK, {"n_tilings": 8, "table_size": 2 ** 16}, seed=1)
    for _ in range(400):
        s = rng.uniform(0, 20, 13)
        src.update_toward(s, int(rng.integers(3)), float(rng.uniform(0, 100)))
    return src


def separated_states(n: int) -> np.ndarray:
    """States more than one tile width apart in every variable (no shared tiles)."""
    base = np.random.default_rng(15).uniform(0, 1, 13) * WIDTHS
    return base + 1.5 * WIDTHS * np.arange(n)[:, None]


def _used(rep, states) -> set[int]:
    return {int(i) for s in states for a in range(3) for i in rep.active_weights(s, a)}


@pytest.mark.parametrize("name, params", [
    ("cmac2d", {"n_tilings": 4, "pairs": ((0, 1), (2, 3), (11, 12)), "table_size": 2 ** 22}),
    ("cmac", {"n_tilings": 8, "tile_widths": tuple(WIDTHS / 2), "table_size": 2 ** 22}),
])
def test_target_equals_source_and_untouched_weights_stay_unset(source, name, params):
    target = complexified(source, name, params, seed=2)
    states = separated_states(5)
    per_state = [_used(target, [s]) for s in states]
    per_pair = [set(target.active_weights(s, a).tolist()) for s in states for a in range(3)]
    assert sum(map(len, per_pair)) == len(set().union(*per_pair)), "(s, a) share weights"
    before = source.weights.copy()
    for s in states:
        np.testing.assert_allclose(target.q_values(s), source.q_values(s), rtol=1e-12)
    assert not np.allclose(source.q_values(states[0]), source.q_values(states[1]))
    used = set().union(*per_state)
    assert int(target.is_set.sum()) == len(used)
    unset = np.ones(target.weights.size, dtype=bool)
    unset[list(used)] = False
    assert not target.is_set[unset].any() and not target.weights[unset].any()
    np.testing.assert_array_equal(source.weights, before)  # the source is only read


def test_one_source_weight_seeds_many_target_weights(source):
    target = complexified(source, "cmac2d", {"n_tilings": 4, "table_size": 2 ** 22}, seed=2)
    s = separated_states(1)[0]
    q = target.q_values(s)
    idx = target.active_weights(s, 1)
    assert idx.size > source.active_weights(s, 1).size  # 78 pairs x 4 > 13 x 8
    np.testing.assert_allclose(target.weights[idx], q[1], rtol=1e-12)


def test_learning_after_the_switch_uses_and_keeps_filled_weights(source):
    target = complexified(source, "cmac2d", {"n_tilings": 4, "table_size": 2 ** 22}, seed=2)
    s = separated_states(1)[0]
    q0 = target.q_values(s).copy()
    target.learn(s, 0, 5.0, None, None)
    q1 = target.q_values(s)
    alpha = target.params.alpha
    np.testing.assert_allclose(q1[0], q0[0] + alpha * (5.0 - q0[0]), rtol=1e-9)
    np.testing.assert_allclose(q1[1:], q0[1:], rtol=1e-12)
    detach(target)
    filled = set(np.flatnonzero(target.is_set).tolist())
    fresh = next(x for x in separated_states(6)[1:] if not filled & _used(target, [x]))
    assert not target.q_values(fresh).any()  # detached: new weights stay 0


def test_swap_inside_a_keeper(source):
    keeper = SmdpKeeper(source, learning=True)
    states = separated_states(3)
    keeper.decide(states[0], 0)
    target = complexified(source, "cmac2d", {"n_tilings": 4, "table_size": 2 ** 22}, seed=2)
    expected = source.q_values(states[1]).copy()
    keeper.swap(target)
    keeper.decide(states[1], 3)  # completes the pending transition with the new learner
    assert keeper.representation is target
    np.testing.assert_allclose(target.q_values(states[1]), expected, rtol=1e-12)


def test_non_tiled_representations_are_rejected(source):
    nn = make_representation("nn", TASK, seed=0)
    with pytest.raises(TransferError, match="tile-coded value learners.*target is 'nn'"):
        complexify(source, nn)
    other = make_representation("cmac", TaskConfig(4, 3), {"table_size": 1024}, seed=0)
    with pytest.raises(TransferError, match="differ in task"):
        complexify(source, other)


def _expected_q(target, source, before, was_set, s):
    """Algorithm 1 by hand: set weights keep their values, unset ones get mean(W_source)."""
    q = []
    for a in range(3):
        idx = target.active_weights(s, a)
        fill = np.mean(source.weights[source.active_weights(s, a)])
        w = np.where(was_set[idx], before[idx], fill)
        q.append(np.mean(w))  # a CMAC's Q: the mean of its active weights
    return np.array(q)


@pytest.mark.parametrize("name, params", [
    ("cmac2d", {"n_tilings": 4, "pairs": ((0, 1), (2, 3), (11, 12)), "table_size": 2 ** 22}),
    ("cmac", {"n_tilings": 8, "tile_widths": tuple(WIDTHS / 2), "table_size": 2 ** 22}),
])
def test_first_touch_of_a_state_sharing_tiles_with_a_learned_one(source, name, params):
    """s2 differs from s1 in variable 0 only, so it shares every tile not involving it. After
    s1 was filled and learned, Q(s2) uses s1's learned weights as they are and fills only the
    unset ones with the average of the source's W(s2, a): not the source's Q(s2)."""
    target = complexified(source, name, params, seed=2)
    s1 = separated_states(1)[0]
    s2 = s1.copy()
    s2[0] += 5 * WIDTHS[0]
    target.q_values(s1)
    for _ in range(3):
        target.learn(s1, 1, 90.0, None, None)  # move s1's weights away from the source
    shared = [set(target.active_weights(s1, a).tolist()) & set(target.active_weights(s2, a)
                                                               .tolist()) for a in range(3)]
    assert all(shared) and all(len(sh) < target.active_weights(s2, 0).size for sh in shared)
    before, was_set = target.weights.copy(), target.is_set.copy()
    expected = _expected_q(target, source, before, was_set, s2)
    q2 = target.q_values(s2)
    np.testing.assert_allclose(q2, expected, rtol=1e-12)
    assert abs(q2[1] - source.q_values(s2)[1]) > 1e-6  # learned shared weights kept: not Q_src
    np.testing.assert_array_equal(target.weights[was_set], before[was_set])  # never overwritten
    newly = target.is_set & ~was_set
    for a in range(3):
        idx = target.active_weights(s2, a)
        fresh = idx[~was_set[idx]]
        assert target.is_set[idx].all() and newly[fresh].all()
        np.testing.assert_allclose(target.weights[fresh],
                                   np.mean(source.weights[source.active_weights(s2, a)]))
    assert int(newly.sum()) == len({int(i) for a in range(3) for i in
                                    target.active_weights(s2, a) if not was_set[i]})
    # a state whose weights are all set already: nothing is filled, Q is the learned mean
    n_set = int(target.is_set.sum())
    np.testing.assert_allclose(target.q_values(s2), q2, rtol=1e-12)
    assert int(target.is_set.sum()) == n_set


def test_fill_is_the_plain_average_of_w_not_the_sources_q():
    """An rbf source weighs its active weights by distance: Algorithm 1's "average of W" is the
    unweighted mean of the weights it uses, which differs from its Q(s, a)."""
    rng = np.random.default_rng(3)
    src = make_representation("rbf", TASK, {"n_tilings": 4, "table_size": 2 ** 16}, seed=1)
    for _ in range(300):
        src.update_toward(rng.uniform(0, 20, 13), int(rng.integers(3)), float(rng.uniform(0, 80)))
    target = complexified(src, "cmac", {"n_tilings": 8, "table_size": 2 ** 22}, seed=2)
    s = rng.uniform(0, 20, 13)
    q = target.q_values(s)
    for a in range(3):
        w = src.weights[src.active_weights(s, a)]
        assert q[a] == pytest.approx(np.mean(w), rel=1e-12)
    assert not np.allclose(q, src.q_values(s))
    by_q = complexified(src, "cmac", {"n_tilings": 8, "table_size": 2 ** 22}, seed=2,
                            rule="q")
    np.testing.assert_allclose(by_q.q_values(s), src.q_values(s), rtol=1e-12)
