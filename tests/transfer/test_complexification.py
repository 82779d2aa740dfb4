"""Algorithm 1: the target reproduces the source where its weights are fresh; others stay unset."""
from __future__ import annotations

import numpy as np
import pytest

from keepaway_sim import TaskConfig
from keeper_agents.representations import make_representation
from keeper_agents.smdp_keeper import SmdpKeeper
from transfer_tools.complexification import complexified, complexify, detach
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
