"""Referee: ball-out and 4-cycle turnover endings; reset placement within bounds."""

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, ServerParams, TaskConfig

FAR_KEEPERS = [[8.0, -8.0], [8.0, 8.0], [-8.0, -8.0]]


def quiet_game(task=None, seed=0):
    return KeepawayGame(task or TaskConfig(), seed=seed, noise=False)


def test_ball_leaving_the_region_ends_the_episode():
    game = quiet_game()
    pos = np.array(FAR_KEEPERS + [[-8.0, 8.0], [-8.0, 7.0], [9.5, 0.0]])
    vel = np.zeros_like(pos)
    vel[-1] = (1.0, 0.0)  # next cycle x = 10.5 >= 10
    game.set_world(pos, vel)
    r = game.step({})
    assert r.done and r.end_reason == "ball_out" and r.cycle == 1
    assert game.done and game.end_reason == "ball_out"
    with pytest.raises(RuntimeError, match="reset"):
        game.step({})


def test_ball_inside_does_not_end():
    game = quiet_game()
    pos = np.array(FAR_KEEPERS + [[-8.0, 8.0], [-8.0, 7.0], [9.0, 0.0]])
    vel = np.zeros_like(pos)
    vel[-1] = (0.5, 0.0)
    game.set_world(pos, vel)
    assert not game.step({}).done


def test_taker_controlling_the_ball_four_cycles_ends_the_episode():
    game = quiet_game()
    # a taker with the ball at its feet, keepers far away: it holds the ball
    pos = np.array(FAR_KEEPERS + [[0.0, 0.0], [-8.0, 8.0], [0.5, 0.0]])
    game.set_world(pos)
    results = [game.step({}) for _ in range(4)]
    assert [r.done for r in results] == [False, False, False, True]
    assert results[-1].end_reason == "taken" and results[-1].cycle == 4


def test_taker_control_must_be_consecutive():
    game = quiet_game()
    pos = np.array(FAR_KEEPERS + [[0.0, 0.0], [-8.0, 8.0], [0.5, 0.0]])
    game.set_world(pos)
    game.step({})
    game.step({})
    # the ball is knocked away from the taker: the count restarts
    pos = game.positions()
    pos[-1] = pos[3] + (3.0, 0.0)
    vel = np.zeros_like(pos)
    game.set_world(pos, vel)
    r = game.step({})
    assert not r.done


@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3), TaskConfig(5, 4, 25.0)])
def test_reset_placement_within_bounds(task):
    half = task.region_size_m / 2
    game = KeepawayGame(task, seed=11)
    n, m = task.n_keepers, task.n_takers
    corners = np.array([[-1, -1], [1, -1], [1, 1]]) * half
    seen_rotations = set()
    for _ in range(60):
        snap = game.snapshot()
        k, t, b = snap["keepers"], snap["takers"], snap["ball"]
        assert snap["cycle"] == 0 and not snap["done"]
        assert tuple(b) == pytest.approx((-half + 4.0, -half + 4.0))
        owner = []
        for i in range(min(n, 3)):
            gaps = np.abs(corners - k[i])  # per axis distance to each corner
            inside = np.all(gaps <= 3.0 + 1e-12, axis=1)
            assert inside.sum() == 1, (i, k[i])
            owner.append(int(np.argmax(inside)))
        assert sorted(owner) == [0, 1, 2]
        seen_rotations.add(tuple(owner))
        assert np.all(np.abs(k[3:]) <= 1.0)
        assert np.all(t[:, 0] >= -half) and np.all(t[:, 0] <= -half + 3.0)
        assert np.all(t[:, 1] <= half) and np.all(t[:, 1] >= half - 3.0)
        assert np.all(snap["keeper_vel"] == 0) and np.all(snap["ball_vel"] == 0)
        game.reset()
    assert len(seen_rotations) == 3  # the corner assignment is rotated at random


def test_collisions_can_be_switched_off():
    task = TaskConfig()
    on = KeepawayGame(task, seed=2, noise=False)
    off = KeepawayGame(task, ServerParams(collisions=False), seed=2, noise=False)
    pos = np.array([[0.0, 0.0], [0.2, 0.0], [8.0, 8.0], [-8.0, 8.0], [-8.0, 7.0], [5.0, 5.0]])
    for g in (on, off):
        g.set_world(pos)
    d_on = np.hypot(*(on.positions()[1] - on.positions()[0]))
    on.step({})
    off.step({})
    p_on, p_off = on.positions(), off.positions()
    assert d_on < 0.6
    assert np.hypot(*(p_on[1] - p_on[0])) >= 0.6 - 1e-9
    assert np.hypot(*(p_off[1] - p_off[0])) < 0.6
