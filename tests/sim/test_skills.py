"""Skills, noise off: a pass reaches its target, hold keeps the ball, takers reach a free ball."""

import numpy as np

from keepaway_sim import KeepawayGame, TaskConfig, layout as L
from keepaway_sim.cycle import make_scratch
from keepaway_sim.params import pack_params
from keepaway_sim.perception import copy_truth, make_world_model
from keepaway_sim.physics import apply_commands, move_all, resolve_collisions
from keepaway_sim.referee import kickable
from keepaway_sim.skills import hold_ball, intercept


def test_pass_reaches_its_target_teammate():
    game = KeepawayGame(TaskConfig(), seed=0, noise=False)
    # K0 with the ball; K1 12 m away is the closest teammate; takers far in the other corner
    pos = np.array([[-6.0, 0.0], [6.0, 0.0], [7.0, 9.0], [-9.0, -9.0], [-8.5, -9.0],
                    [-5.5, 0.0]])
    game.set_world(pos)
    assert game.deciding_keepers() == [0]
    game.step({0: 1})  # pass to the closest teammate
    receiver = None
    for _ in range(40):
        assert game.deciding_keepers() in ([], [1])
        if game.deciding_keepers():
            receiver = 1
            break
        game.step({})
    assert receiver == 1
    speed = np.hypot(*game.snapshot()["ball_vel"])
    assert 0.3 < speed < 1.6  # arrives slowed down near pass_end_speed, not at full speed


def test_pass_picks_the_kth_closest_teammate():
    game = KeepawayGame(TaskConfig(), seed=0, noise=False)
    pos = np.array([[0.0, 0.0], [-7.0, 0.0], [0.0, 5.0], [9.0, -9.0], [8.5, -9.0],
                    [0.5, 0.0]])
    game.set_world(pos)
    game.step({0: 2})  # second closest teammate: keeper 1 at 7 m (keeper 2 is at 5 m)
    vel = game.snapshot()["ball_vel"]
    assert vel[0] < -1.0 and abs(vel[1]) < 0.05


def _hold_against(noise_value, cycles=60):
    task = TaskConfig(3, 1)
    pr = pack_params(task, noise=noise_value is not None)
    n, m = 3, 1
    p = n + m
    pos = np.array([[0.0, 0.0], [8.0, 8.0], [-8.0, 8.0], [1.6, 0.4], [0.6, 0.0]])
    vel = np.zeros_like(pos)
    body = np.zeros(p)
    acc, ctype, c1, c2 = make_scratch(n, m)
    rng = np.random.default_rng(0)
    for _ in range(cycles):
        ctype[:] = 0
        hold_ball(0, n, m, pr[L.HOLD_KICK_RATIO], pos, vel, body, ctype, c1, c2, p, pr)
        noise = rng.random(L.cycle_noise_size(n, m))
        apply_commands(pos, vel, body, acc, ctype, c1, c2, noise, 0, p, pr)
        move_all(pos, vel, acc, noise, 0, p, pr)
        resolve_collisions(pos, vel, p, pr)
        vel[3] = 0.0
        pos[3] = (1.6, 0.4)  # the taker stands still
        yield kickable(pos, 0, p, pr), kickable(pos, 3, p, pr), pos[p].copy()


def test_hold_keeps_the_ball_kickable_against_a_stationary_taker():
    results = list(_hold_against(None))
    assert all(k for k, _, _ in results)
    assert not any(t for _, t, _ in results[1:])  # shielded out of the taker's reach
    ball = results[-1][2]
    assert np.hypot(ball[0] - 1.6, ball[1] - 0.4) > 1.085


def test_hold_with_noise_still_keeps_the_ball():
    results = list(_hold_against(True))
    assert np.mean([k for k, _, _ in results]) > 0.95


def test_takers_reach_a_free_ball():
    game = KeepawayGame(TaskConfig(), seed=0, noise=False)
    pos = np.array([[9.0, -9.0], [9.0, 9.0], [-9.0, -9.0], [-8.0, 8.0], [-8.0, 7.0],
                    [-3.0, 3.0]])
    game.set_world(pos)
    reached = False
    for _ in range(20):
        game.step({})
        snap = game.snapshot()
        if np.min(np.hypot(*(snap["takers"] - snap["ball"]).T)) <= 1.085:
            reached = True
            break
    assert reached


def test_intercept_prediction_meets_a_rolling_ball():
    task = TaskConfig()
    pr = pack_params(task, noise=False)
    pos = np.array([[0.0, 5.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0],
                    [-8.0, 0.0]])
    vel = np.zeros_like(pos)
    vel[-1] = (2.0, 0.0)
    t, x, y = intercept(0, pos, vel, np.zeros(5), 5, pr)
    assert 0 < t < 20
    # the predicted point is on the ball's path, where the ball is after t cycles
    dist = 2.0 * (1 - 0.94 ** t) / (1 - 0.94)
    assert abs(x - (-8.0 + dist)) < 1e-9 and y == 0.0


def test_hold_places_the_ball_45_degrees_off_the_taker_line_away_from_its_heading():
    task = TaskConfig(3, 1)
    pr = pack_params(task, noise=False)
    n, m, p = 3, 1, 4
    # keeper at the origin, taker 2 m to its left heading "up" (+y): ball goes to -45 degrees
    pos = np.array([[0.0, 0.0], [8.0, 8.0], [-8.0, 8.0], [-2.0, 0.0], [0.5, 0.0]])
    vel = np.zeros_like(pos)
    body = np.array([0.0, 0.0, 0.0, np.pi / 2])
    acc, ctype, c1, c2 = make_scratch(n, m)
    hold_ball(0, n, m, 0.7, pos, vel, body, ctype, c1, c2, p, pr)
    noise = np.full(L.cycle_noise_size(n, m), 0.5)
    apply_commands(pos, vel, body, acc, ctype, c1, c2, noise, 0, p, pr)
    move_all(pos, vel, acc, noise, 0, p, pr)
    r = 0.3 + 0.085 + 0.7 * 0.7
    np.testing.assert_allclose(pos[p], [r * np.cos(-np.pi / 4), r * np.sin(-np.pi / 4)],
                               atol=1e-9)
    # heading "down" instead: the other side
    pos[p] = (0.5, 0.0)
    vel[:] = 0.0
    body[3] = -np.pi / 2
    ctype[:] = 0
    hold_ball(0, n, m, 0.7, pos, vel, body, ctype, c1, c2, p, pr)
    apply_commands(pos, vel, body, acc, ctype, c1, c2, noise, 0, p, pr)
    move_all(pos, vel, acc, noise, 0, p, pr)
    np.testing.assert_allclose(pos[p], [r * np.cos(np.pi / 4), r * np.sin(np.pi / 4)], atol=1e-9)


def test_hold_does_not_kick_a_ball_already_in_place():
    task = TaskConfig(3, 1)
    pr = pack_params(task, noise=False)
    r = 0.3 + 0.085 + 0.7 * 0.7
    pos = np.array([[0.0, 0.0], [8.0, 8.0], [-8.0, 8.0], [-9.0, -9.0], [r, 0.0]])
    vel = np.zeros_like(pos)
    body = np.zeros(4)
    acc, ctype, c1, c2 = make_scratch(3, 1)
    hold_ball(0, 3, 1, 0.7, pos, vel, body, ctype, c1, c2, 4, pr)
    assert ctype[0] != 3  # no kick (CMD_KICK); at most a turn toward the centre


def test_a_taker_leaves_a_ball_its_teammate_controls_alone():
    from keepaway_sim.behaviour import taker_commands
    from keepaway_sim.physics import CMD_DASH, CMD_KICK

    task = TaskConfig(3, 2)
    pr = pack_params(task, noise=False)
    # taker 3 has the ball at its feet, keepers far; taker 4 is 3 m away facing the ball
    pos = np.array([[9.0, -9.0], [9.0, 9.0], [-9.0, -9.0], [0.0, 0.0], [-3.0, 0.0],
                    [0.0, 0.6]])
    vel = np.zeros_like(pos)
    body = np.zeros(5)
    acc, ctype, c1, c2 = make_scratch(3, 2)
    wm = make_world_model(3, 2)
    copy_truth(pos, vel, body, 3, 2, *wm[:4])
    taker_commands(*wm[:4], 3, 2, pr, ctype, c1, c2)
    assert ctype[3] == CMD_KICK  # the closest taker holds (moves the ball in front of it)
    assert ctype[4] != CMD_DASH  # the other does not run in
    pos[3] = (-1.0, 5.0)  # now nobody controls it: both go for it
    ctype[:] = 0
    copy_truth(pos, vel, body, 3, 2, *wm[:4])
    taker_commands(*wm[:4], 3, 2, pr, ctype, c1, c2)
    assert ctype[4] == CMD_DASH
