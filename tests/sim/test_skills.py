"""Skills, noise off: a pass reaches its target, hold keeps the ball, takers reach a free ball."""

import numpy as np
import pytest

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


# ---- UT Keepaway skills (KeepawayParams ut_*), against hand-computed UT formulas ----

from keepaway_sim.params import KeepawayParams, ServerParams, simple_skills  # noqa: E402
from keepaway_sim.physics import CMD_DASH, CMD_KICK, CMD_TURN, dash_accel  # noqa: E402
from keepaway_sim import skills as S  # noqa: E402

KICK_DIST = 0.3 + 0.085 + 0.7


def _ut_world(pos, body=None, vel=None):
    """Noise-free 3v2 parameters, collisions off, and command arrays for a hand-made world."""
    pos = np.asarray(pos, dtype=float)
    p = len(pos) - 1
    pr = pack_params(TaskConfig(3, p - 3), ServerParams(collisions=False), noise=False)
    body = np.zeros(p) if body is None else np.asarray(body, dtype=float)
    vel = np.zeros_like(pos) if vel is None else np.asarray(vel, dtype=float)
    return pr, pos, vel, body, np.zeros(p, dtype=np.int64), np.zeros(p), np.zeros(p)


def test_kick_speed_to_travel_is_the_rounded_geometric_series():
    pr = pack_params(TaskConfig())
    # n = log(1 + 10 (1/0.94 - 1) / 1.2) / log(1/0.94) = 6.89 -> 7 cycles: v0 = 1.2 / 0.94^7
    assert S.ut_kick_speed_to_travel(10.0, 1.2, pr) == pytest.approx(1.2 / 0.94 ** 7)
    # 25 m: n = 13.67 -> 14
    assert S.ut_kick_speed_to_travel(25.0, 1.2, pr) == pytest.approx(1.2 / 0.94 ** 14)
    assert S.ut_kick_speed_to_travel(10.0, 0.0, pr) == pytest.approx(10.0 * 0.06)


def test_kick_to_shoots_with_the_power_for_the_wanted_speed():
    # keeper at the origin facing +x, ball 0.5 m ahead at rest, target 10 m beyond the ball
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], [0.5, 0.0]])
    S.ut_kick_to(0, 10.5, 0.0, 1.2, 3, 2, pos, vel, body, ct, a1, a2, 5, pr)
    rate = 0.027 * (1 - 0.25 * (0.5 - 0.385) / 0.7)
    assert ct[0] == CMD_KICK
    assert a1[0] == pytest.approx(1.2 / 0.94 ** 7 / rate)  # about 71.5
    assert a2[0] == pytest.approx(0.0)


def test_kick_to_repositions_a_ball_behind_the_body_before_passing():
    # ball 0.9 m behind: kick rate 0.027 (1 - 0.25 - 0.25 * 0.515 / 0.7); the pass would need
    # 121 > 1.05 * 100 power, so kickBallCloseToBody(0, 0.16) puts it 0.497 m in front first
    ball = [-0.9, 0.0]
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], ball])
    S.ut_kick_to(0, 9.1, 0.0, 1.2, 3, 2, pos, vel, body, ct, a1, a2, 5, pr)
    rate = 0.027 * (1 - 0.25 - 0.25 * (0.9 - 0.385) / 0.7)
    spot = 0.3 + 0.085 + 0.7 * 0.16
    assert ct[0] == CMD_KICK
    assert a1[0] == pytest.approx((spot + 0.9) / rate)  # about 91.4
    assert a2[0] == pytest.approx(0.0)
    # with a taker within 2 m of the ball, up to 1.30 x max power is accepted: shoot at 100
    pos[3] = (-1.5, 1.0)
    ct[:] = 0
    S.ut_kick_to(0, 9.1, 0.0, 1.2, 3, 2, pos, vel, body, ct, a1, a2, 5, pr)
    assert ct[0] == CMD_KICK and a1[0] == pytest.approx(100.0) and a2[0] == pytest.approx(0.0)


def test_ut_hold_stays_still_and_turns_to_the_opponent_goal():
    # no taker within 5 m; the ball lies on the stay-still spot (0.7 m at angle 0): turn
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], [0.7, 0.0]],
        body=[np.pi / 2, 0, 0, 0, 0])
    S.ut_hold_ball(0, 3, 2, 0.7, S.KEEPER_SIDE, pos, vel, body, ct, a1, a2, 5, pr)
    # UT checks the spot at the body-relative angle 0 taken as a global direction, then turns
    # the body (at 90 degrees) to the opponent goal at (52.5, 0): moment -90
    assert ct[0] == CMD_TURN and a1[0] == pytest.approx(-90.0)
    # the ball in front of a body at 90 degrees is not on that spot: kickBallCloseToBody(0, 0.7)
    pos[5] = (0.0, 0.7)
    ct[:] = 0
    S.ut_hold_ball(0, 3, 2, 0.7, S.KEEPER_SIDE, pos, vel, body, ct, a1, a2, 5, pr)
    rate = 0.027 * (1 - 0.25 * (0.7 - 0.385) / 0.7)
    assert ct[0] == CMD_KICK
    assert a1[0] == pytest.approx((0.3 + 0.085 + 0.7 * 0.7 - 0.7) / rate)
    assert a2[0] == pytest.approx(0.0, abs=1e-9)


def test_ut_hold_shields_45_degrees_away_from_the_taker_heading():
    # taker 2 m to the left heading +y: UT aims at -45 degrees; the ball lands on the spot
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [8.0, 8.0], [-8.0, 8.0], [-2.0, 0.0], [-9.0, 9.0], [0.5, 0.0]],
        body=[0.0, 0.0, 0.0, np.pi / 2, 0.0])
    S.ut_hold_ball(0, 3, 2, 0.7, S.KEEPER_SIDE, pos, vel, body, ct, a1, a2, 5, pr)
    acc = np.zeros_like(pos)
    noise = np.full(L.cycle_noise_size(3, 2), 0.5)
    apply_commands(pos, vel, body, acc, ct, a1, a2, noise, 0, 5, pr)
    move_all(pos, vel, acc, noise, 0, 5, pr)
    r = 0.3 + 0.085 + 0.7 * 0.7
    np.testing.assert_allclose(pos[5], [r * np.cos(-np.pi / 4), r * np.sin(-np.pi / 4)],
                               atol=1e-9)


def test_cycles_to_point_simulates_the_dashes():
    # from rest, full-power dashes move 0.6, 0.84, 0.936, 0.974, 0.990 m: within 1.085 m of a
    # point 5 m ahead after 5 cycles; a steady 1.0 m/cycle would say 4
    pr, pos, vel, body, *_ = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], [5.0, 0.0]])
    assert S.ut_cycles_to_point(0, 5.0, 0.0, True, pos, vel, body, pr) == 5
    assert S.ut_cycles_to_point(0, 5.0, 0.0, False, pos, vel, body, pr) == 5
    assert S.ut_cycles_for_distance(5.0, 0.0, pr) == 5
    # facing away: the first cycles are turns (inertia 5 at rest: one 180-degree turn suffices)
    body[0] = np.pi
    assert S.ut_cycles_to_point(0, 5.0, 0.0, True, pos, vel, body, pr) == 6


def test_ut_intercept_meets_a_rolling_ball_one_cycle_later_than_steady_speed():
    # ball at 10 m rolling at 1.0 m/cycle toward a player at rest facing it. Positions
    # 10 - (1 - 0.94^t)/0.06: t=5 5.565, t=6 4.831. Simulated full dashes reach 4.340 m after
    # 5 cycles (1.22 m short) and the ball at t=6; the steady-speed estimate says t=5.
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], [10.0, 0.0]])
    vel[5] = (-1.0, 0.0)
    t = S.ut_intercept(0, S.KEEPER_SIDE, 3, pos, vel, body, ct, a1, a2, 5, pr)
    assert t == 6
    assert ct[0] == CMD_DASH and a1[0] == pytest.approx(100.0)
    t_simple, _, _ = intercept(0, pos, vel, body, 5, pr)
    assert t_simple == 5


def test_turn_threshold_is_7_degrees_in_move_to_pos():
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], [5.0, 5.0]])
    thr = pr[L.WHEN_TO_TURN_DEG] * np.pi / 180
    assert pr[L.WHEN_TO_TURN_DEG] == 7.0
    for deg, expected in ((6.0, CMD_DASH), (8.0, CMD_TURN)):
        a = np.radians(deg)
        ct[:] = 0
        S.ut_move_to_pos(0, 10 * np.cos(a), 10 * np.sin(a), thr, 0.0, pos, vel, body, ct, a1, a2,
                         pr)
        assert ct[0] == expected
    assert a1[0] == pytest.approx(8.0)  # one turn, at rest: moment = angle


def test_negative_dash_toward_a_point_behind_reaches_the_physics():
    pr, pos, vel, body, ct, a1, a2 = _ut_world(
        [[0.0, 0.0], [9.0, 9.0], [9.0, -9.0], [-9.0, 9.0], [-9.0, 8.0], [5.0, 5.0]])
    # getPowerForDash to a point 1 m behind: -1 / 0.006 = -167 -> min power -100
    assert S.ut_power_for_dash(-1.0, 0.0, 0.0, 0.0, 0.0, 1, pr) == pytest.approx(-100.0)
    # moveToPos with dDistBack 3 (the takers' mark()): a point 2 m behind is dashed to backwards
    S.ut_move_to_pos(0, -2.0, 0.0, np.radians(25), 3.0, pos, vel, body, ct, a1, a2, pr)
    assert ct[0] == CMD_DASH and a1[0] == pytest.approx(-100.0)
    ax, ay = dash_accel(body[0], a1[0], pr)
    assert ax == pytest.approx(-0.6) and ay == pytest.approx(0.0)
    # a moving player braking near its target dashes backwards too (overshoot)
    assert S.ut_power_for_dash(0.3, 0.0, 0.0, 0.8, 0.0, 1, pr) == pytest.approx(-0.5 / 0.006)


def test_cone_counts_as_get_nr_in_set_in_cone():
    pos = np.array([[0.0, 0.0], [10.0, 0.0], [5.0, 1.0], [5.0, 2.0], [11.0, 0.0], [0.0, 0.0]])
    # from (0, 0) to (10, 0), width 0.3: (5, 1) is inside (1 < 1.5), (5, 2) outside, (11, 0)
    # beyond the end
    assert S.ut_n_in_cone(2, 3, 0.3, 0.0, 0.0, 10.0, 0.0, pos) == 1
    assert S.ut_n_in_cone(2, 3, 0.3, 0.0, 0.0, 0.0, 0.0, pos) == 0  # zero length: nobody


def test_takers_mark_the_keeper_with_the_fewest_takers_in_its_pass_lane():
    # 3v3: keeper 2 has the ball; keeper 0's lane holds taker 3, keeper 1's lane is free but a
    # taker stands 3 m from keeper 1 (keeper 0's nearest taker is farther)
    pos = np.array([[-8.0, 0.0], [0.0, 8.0], [0.0, -8.0], [-4.0, -4.0], [3.0, 8.0],
                    [8.0, -8.0], [0.0, -7.5]])
    assert S.ut_most_open_keeper(2, 3, 3, pos) == 1
    from keepaway_sim.behaviour import most_open_keeper
    assert most_open_keeper(pos, 3, 3, 2) == 0  # the simplified criterion differs
    # the ball holder itself comes first when it has the lowest index (UT iterates in order)
    assert S.ut_most_open_keeper(0, 3, 3, pos) == 0


def test_follow_through_only_while_the_passer_keeps_the_ball():
    # a pass from a ball behind the body: the first kick repositions it, the passer still has it
    # next cycle and repeats the pass without deciding; once the ball left, it has no passer
    pos = np.array([[0.0, 0.0], [8.0, 0.0], [0.0, 9.0], [-9.0, 9.0], [-9.0, 8.5], [-0.9, 0.0]])
    game = KeepawayGame(TaskConfig(), seed=0, noise=False)
    game.set_world(pos, body=np.zeros(5))
    game.step({0: 1})
    assert game.snapshot()["passer"] == 0 and game.deciding_keepers() == []
    for _ in range(5):
        game.step({})
        if game.snapshot()["passer"] == -1:
            break
    assert game.snapshot()["passer"] == -1
    ball = game.snapshot()["ball"]
    assert np.hypot(*ball) > KICK_DIST  # it left because it was passed, not taken


def test_ut_skills_are_deterministic_and_differ_from_the_simple_ones():
    def run(behaviour):
        game = KeepawayGame(TaskConfig(), seed=3, behaviour=behaviour)
        traj = []
        for _ in range(300):
            r = game.step({k: 1 for k in game.deciding_keepers()})
            traj.append(game.snapshot()["ball"].copy())
            if r.done:
                game.reset()
        return np.array(traj)

    a = run(KeepawayParams())
    np.testing.assert_array_equal(a, run(KeepawayParams()))
    assert not np.array_equal(a, run(simple_skills()))


def _close_world(keeper_at):
    """Keeper 0 at the origin facing north; ball 1.6 m north rolling 0.6 m/cycle at it (1.0 m
    away next cycle, 0.436 m the one after: not kickable now, reached within 3 cycles)."""
    return _ut_world([keeper_at, [9.0, -9.0], [9.0, 9.0], [-9.0, -9.0], [-9.0, 9.0], [0.0, 1.6]],
                     body=[np.pi / 2, 0.0, 0.0, 0.0, 0.0],
                     vel=[[0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0.0, -0.6]])


def test_intercept_close_turns_to_the_own_frame_heading_when_the_ball_comes_anyway():
    # interceptClose: one turn to angle 0 (east) at rest is -90 degrees; after a second (null)
    # turn the ball is 0.436 m away (< 0.8 kickable) and the body within 25 degrees of east:
    # the turn is sent. predictCommandToInterceptBall alone dashes at the ball.
    pr, pos, vel, body, ct, a1, a2 = _close_world([0.0, 0.0])
    assert S.ut_intercept(0, S.KEEPER_SIDE, 3, pos, vel, body, ct, a1, a2, 5, pr) == 1
    assert ct[0] == CMD_TURN and a1[0] == pytest.approx(-90.0)
    pr[L.UT_INTERCEPT_CLOSE] = 0.0
    ct[:] = 0
    S.ut_intercept(0, S.KEEPER_SIDE, 3, pos, vel, body, ct, a1, a2, 5, pr)
    assert ct[0] == CMD_DASH


def test_intercept_close_dashes_at_once_with_an_opponent_within_3_m():
    # the same scene seen by taker 3 (its own frame is mirrored: angle 0 points west). Keepers
    # far: it turns +90 degrees. A keeper 2.5 m away: the one dash to the body line's meeting
    # point with the 0.502 m circle around the ball's next position, the one nearer in the
    # taker's frame (y = 1.0 - 0.502), power 0.498 / 0.006
    pr, pos, vel, body, ct, a1, a2 = _close_world([0.0, 0.0])
    pos[[0, 3]] = pos[[3, 0]]
    body[[0, 3]] = body[[3, 0]]
    assert S.ut_intercept(3, S.TAKER_SIDE, 3, pos, vel, body, ct, a1, a2, 5, pr) == 1
    assert ct[3] == CMD_TURN and a1[3] == pytest.approx(90.0)
    pos[0] = (0.0, 2.5)
    ct[:] = 0
    S.ut_intercept(3, S.TAKER_SIDE, 3, pos, vel, body, ct, a1, a2, 5, pr)
    r = 0.3 + 0.085 + 0.7 / 6
    assert ct[3] == CMD_DASH and a1[3] == pytest.approx((1.0 - r) / 0.006)


def test_ut_takers_dash_backwards_at_a_held_ball_behind_them():
    # UT takers (taker_rush_held_ball off) intercept a held ball: the ball 1.4 m behind the
    # taker, its keeper next to it: interceptClose sends a full backward dash (server 19 clips
    # it to nothing: KeepawayParams.taker_rush_held_ball); the stand-in turns toward the ball
    from keepaway_sim.behaviour import taker_commands

    task = TaskConfig(3, 2, 20.0, "server19")
    pos = np.array([[-1.8, 0.4], [9.0, -9.0], [9.0, 9.0], [0.0, 0.0], [5.0, 5.0],
                    [-1.4, 0.0]])
    vel = np.zeros_like(pos)
    body = np.zeros(5)
    wm = make_world_model(3, 2)
    copy_truth(pos, vel, body, 3, 2, *wm[:4])
    for rush, expected in ((False, CMD_DASH), (True, CMD_TURN)):
        pr = pack_params(task, keepaway=KeepawayParams(taker_rush_held_ball=rush), noise=False)
        ct, c1, c2 = np.zeros(5, dtype=np.int64), np.zeros(5), np.zeros(5)
        taker_commands(*wm[:4], 3, 2, pr, ct, c1, c2)
        assert ct[3] == expected
        if expected == CMD_DASH:
            assert c1[3] == pytest.approx(-100.0)

