"""State variables on constructed positions against hand-computed values (3v2 and 4v3)."""

import math

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, TaskConfig
from keepaway_sim.state_vars import state_of

ANG_A = math.degrees(math.atan2(4, 3))  # direction of (3, 4) from K1


def test_3v2_state_vector_by_hand():
    # K1 (1,1); keepers A (4,5) at 5 m, B (-5,1) at 6 m; takers P (1,-1) at 2 m, Q (2,2) at sqrt 2
    pos = np.array([[1, 1], [4, 5], [-5, 1], [1, -1], [2, 2], [0, 0]], dtype=float)
    expected = [
        math.sqrt(2),                      # dist(K1, C)
        5.0, 6.0,                          # dist(K1, K2), dist(K1, K3): A, B
        math.sqrt(2), 2.0,                 # dist(K1, T1), dist(K1, T2): Q, P
        math.sqrt(41), math.sqrt(26),      # dist(K2, C), dist(K3, C)
        math.sqrt(8), math.sqrt(2),        # dist(T1, C), dist(T2, C)
        math.sqrt(13), math.sqrt(40),      # min dist(A, T), min dist(B, T)
        ANG_A - 45.0, 90.0,                # min angle at K1: A-Q, B-P
    ]
    s = state_of(pos, 0, 3, 2)
    assert s.shape == (TaskConfig().n_state_vars,) == (13,)
    np.testing.assert_allclose(s, expected, rtol=1e-12)


def test_4v3_state_vector_by_hand():
    # K1 (1,1); D (1,-3) 4 m, A (4,5) 5 m, B (-5,1) 6 m; takers P (1,-1), Q (2,2), R (-2,5)
    pos = np.array([[1, 1], [4, 5], [-5, 1], [1, -3], [1, -1], [2, 2], [-2, 5], [0, 0]],
                   dtype=float)
    expected = [
        math.sqrt(2),
        4.0, 5.0, 6.0,                                   # D, A, B
        math.sqrt(2), 2.0, 5.0,                          # Q, P, R
        math.sqrt(10), math.sqrt(41), math.sqrt(26),
        math.sqrt(8), math.sqrt(2), math.sqrt(29),
        2.0, math.sqrt(13), 5.0,                         # D-P, A-Q, B-R
        0.0, ANG_A - 45.0, 180.0 - math.degrees(math.atan2(4, -3)),  # D-P, A-Q, B-R
    ]
    s = state_of(pos, 0, 4, 3)
    assert s.shape == (TaskConfig(4, 3).n_state_vars,) == (19,)
    np.testing.assert_allclose(s, expected, rtol=1e-9, atol=1e-9)


def test_state_is_relative_to_the_asked_keeper():
    game = KeepawayGame(TaskConfig(), seed=5)
    pos = game.positions()
    for k in range(3):
        s = game.state(k)
        assert s[0] == pytest.approx(np.hypot(*pos[k]))
        others = sorted(np.hypot(*(pos[j] - pos[k])) for j in range(3) if j != k)
        assert s[1:3] == pytest.approx(others)
        assert np.all(s[11:] >= 0) and np.all(s[11:] <= 180)


def test_counts_match_reference():
    assert TaskConfig(3, 2).n_state_vars == 13
    assert TaskConfig(4, 3).n_state_vars == 19
    assert TaskConfig(5, 4).n_state_vars == 25
