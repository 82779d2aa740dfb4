"""Tile-coding kernels: hand-computed tiles, locality, deterministic hashing."""

import numpy as np

from keeper_agents.representations import tile_coding as tc


def test_tile_coordinates_match_hand_computed():
    state = np.array([3.0, 5.5])
    widths = np.array([2.0, 1.0])
    coords = tc.tile_coordinates(state, widths, np.array([[0], [1]]), 4)
    # var 0: floor(3/2 + t/4) for t = 0..3 ; var 1: floor(5.5 + t/4)
    assert coords[:, :, 0].tolist() == [[1, 1, 2, 2], [5, 5, 6, 6]]
    pair = tc.tile_coordinates(state, widths, np.array([[0, 1]]), 4)[0]
    # dim 0 shift t/4, dim 1 shift (3t mod 4)/4: 0, .75, .5, .25
    assert pair.tolist() == [[1, 5], [1, 6], [2, 6], [2, 5]]


def test_active_tiles_are_the_hashes_of_the_coordinates():
    state = np.array([3.0, 5.5, 170.0])
    widths = np.array([2.0, 1.0, 10.0])
    groups = np.array([[0], [1], [2]])
    idx = tc.active_tiles(state, widths, groups, 8, 3, 1 << 20)
    coords = tc.tile_coordinates(state, widths, groups, 8)
    assert idx.shape == (3, 24)
    for a in range(3):
        for g in range(3):
            for t in range(8):
                expect = tc.hash_tile(g, t, coords[g, t], a, 3, 1 << 20)
                assert idx[a, g * 8 + t] == expect
    assert idx.min() >= 0 and idx.max() < 1 << 20
    assert len(set(idx[0]) & set(idx[1])) == 0  # actions use distinct weights
    assert np.all(idx[1] == idx[0] + 1)  # ... adjacent ones (one cache line per tile)


def test_hash_is_deterministic_and_spread():
    a = tc.hash_tile(3, 7, np.array([12, -4]), 1, 2, 1000)
    assert a == tc.hash_tile(3, 7, np.array([12, -4]), 1, 2, 1000) and 0 <= a < 1000
    values = [tc.hash_tile(0, 0, np.array([c]), 0, 1, 64) for c in range(6400)]
    counts = np.bincount(values, minlength=64)
    assert counts.min() > 50 and counts.max() < 150  # roughly uniform over the table


def test_nearby_states_share_most_tiles_far_states_none(states):
    widths = np.array([2, 2, 3, 2, 3, 2, 3, 3, 3, 4, 4, 10, 10], dtype=float)
    groups = np.arange(13).reshape(-1, 1)
    s = states[0]
    base = set(tc.active_tiles(s, widths, groups, 32, 1, 1 << 20)[0])
    near = set(tc.active_tiles(s + 0.05 * widths, widths, groups, 32, 1, 1 << 20)[0])
    far = set(tc.active_tiles(s + 3.0 * widths, widths, groups, 32, 1, 1 << 20)[0])
    assert len(base) >= 0.99 * 416  # distinct up to a rare hash collision
    assert len(base & near) >= 0.9 * 416
    assert len(base & far) == 0


def test_rbf_features_on_a_fixed_input():
    idx, coef = tc.rbf_features(np.array([2.5]), np.array([2.0]), 1, 0.25, 2, 1 << 16)
    # u = 1.25: centres at 0.5, 1.5, 2.5 tile widths -> d = 0.75, -0.25, -1.25
    phi = np.exp(-0.5 * (np.array([0.75, -0.25, -1.25]) / 0.25) ** 2)
    np.testing.assert_allclose(coef, phi / phi.sum(), rtol=1e-12)
    coords = [np.array([c]) for c in (0, 1, 2)]
    assert idx[1].tolist() == [tc.hash_tile(0, 0, c, 1, 2, 1 << 16) for c in coords]


def test_linear_q_and_add_scaled_accumulate_collisions():
    w = np.zeros(10)
    is_set = np.zeros(10, dtype=bool)
    tc.add_scaled(w, is_set, np.array([1, 1, 4]), np.array([1.0, 1.0, 0.5]), 2.0)
    assert w.tolist() == [0, 4, 0, 0, 1, 0, 0, 0, 0, 0]
    assert np.flatnonzero(is_set).tolist() == [1, 4]
    q = tc.linear_q(w, np.array([[1, 4], [0, 4]]), np.array([0.5, 0.5]))
    assert q.tolist() == [2.5, 0.5]
    assert tc.any_unset(is_set, np.array([1, 0])) and not tc.any_unset(is_set, np.array([4]))
