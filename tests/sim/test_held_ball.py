"""The UT takers at a ball a keeper holds, and the whole-number commands the UT players send
(KeepawayParams.ut_int_commands); scenes computed by hand."""

import math

import numpy as np

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim.cycle import int_command_args, unpack_world
from keepaway_sim.params import pack_params, physics_preset
from keepaway_sim.physics import CMD_DASH, CMD_TURN, DEG, dash_accel
from keepaway_sim.skills import TAKER_SIDE, ut_dash_state, ut_intercept


def test_a_taker_with_its_back_to_a_held_ball_dashes_backwards_which_server19_ignores():
    # Why the UT takers freeze under server19. Taker 3 at the origin faces -y (body -90), the
    # ball lies still 1.4 m behind it at (0, 1.4), held by keeper 0 at (0.6, 2.0) (0.85 m from
    # the ball, 2.09 m from the taker: "opponent close"). BasicPlayer::interceptClose: the body
    # line x = 0 meets the circle of 0.3 + 0.085 + 0.7/6 = 0.502 m around the ball at y = 0.898
    # and 1.902; the taker's own frame is mirrored, so s1 = (0, 0.898): getPowerForDash of
    # -0.898 m along the body in one cycle is -0.898 / 0.006 = -150, clipped to minpower -100
    # (the UT reads "minpower", the kick range, never min_dash_power); its prediction moves it
    # 100 * 0.006 = 0.6 m back to (0, 0.6), 0.8 m from the ball, inside 0.95 kickable
    # (1.031 m), and with an opponent within 3 m interceptClose takes that dash at once;
    # predictCommandToInterceptBall reaches the ball in 1 < 3 cycles and sends it.
    task = TaskConfig(3, 2, 20.0, "server19")
    pr = pack_params(task, keepaway=KeepawayParams(taker_rush_held_ball=False))
    pos = np.array([[0.6, 2.0], [8.0, 8.0], [-8.0, 8.0], [0.0, 0.0], [9.0, -9.0], [0.0, 1.4]])
    vel = np.zeros_like(pos)
    body = np.array([0.0, 0.0, 0.0, -90.0 * DEG, 0.0])
    ctype = np.zeros(5, dtype=np.int64)
    c1 = np.zeros(5)
    c2 = np.zeros(5)
    ut_intercept(3, TAKER_SIDE, 3, pos, vel, body, ctype, c1, c2, 5, pr)
    assert ctype[3] == CMD_DASH and c1[3] == -100.0
    x, y, _, _ = ut_dash_state(c1[3], 0.0, 0.0, 0.0, 0.0, body[3], pr)
    assert abs(x) < 1e-12 and abs(y - 0.6) < 1e-12  # what the taker believes it does
    # server 19 (min_dash_power 0, rcssserver serverparam.cpp "[17.0.0] -100.0 -> 0.0"):
    # Player::dash clips the power to 0 before its back_dash test, so nothing moves
    assert dash_accel(body[3], c1[3], pr) == (0.0, 0.0)
    v9 = pack_params(TaskConfig(3, 2, 20.0, "v9"))
    ax, ay = dash_accel(body[3], c1[3], v9)
    assert abs(ax) < 1e-12 and abs(ay - 0.6) < 1e-12


def test_int_command_args_truncate_towards_zero():
    # SoccerCommand's "%d" of an (int) cast: 0.29 and -0.71 degree turns become (turn 0)
    c1 = np.array([0.2923, -0.7077, -100.0, 37.9, -99.6, 100.0])
    c2 = np.array([0.0, 0.0, 0.0, -12.6, 0.0, 45.99])
    s1 = np.empty(6)
    s2 = np.empty(6)
    int_command_args(c1, c2, s1, s2)
    assert s1.tolist() == [0.0, 0.0, -100.0, 37.0, -99.0, 100.0]
    assert s2.tolist() == [0.0, 0.0, 0.0, -12.0, 0.0, 45.0]


def _holder_turn(ut_int_commands: bool) -> float:
    # Keeper 0 at the origin, body 0.5 degrees, holds a still ball at its stay-still spot
    # (0.7, 0) (holdBall: no taker within 5 m, so angle 0 relative to the body, used as a
    # global direction; 0.7 m is hold_kick_ratio); the takers are far. holdBall turns to the
    # opponent goal (52.5, 0): turnBodyToPoint's moment is -0.5 (speed 0), which the UT player
    # sends as (turn 0).
    task = TaskConfig(3, 2, 20.0, "server19")
    beh = KeepawayParams(perception="full", ut_int_commands=ut_int_commands)
    game = KeepawayGame(task, seed=3, behaviour=beh)
    pos = np.array([[0.0, 0.0], [8.0, 8.0], [-8.0, 8.0], [-9.0, -9.0], [9.0, -9.0],
                    [0.7, 0.0]])
    game.set_world(pos, body=np.array([0.5 * DEG, 0.0, 0.0, 0.0, 0.0]))
    assert game.deciding_keepers() == [0]
    game.step({0: 0})
    ctype = unpack_world(game._fw, game._iw, 3, 2)[13]
    assert ctype[0] == CMD_TURN  # keeper 0's command: a turn
    return game.snapshot()["keeper_body"][0] / DEG


def test_a_holders_turn_below_a_degree_is_sent_as_turn_0():
    assert abs(_holder_turn(True) - 0.5) < 1e-9  # (turn 0): the body does not move
    off = _holder_turn(False)  # -0.5 * (1 + U(-0.1, 0.1)) executed: within 0.05 of 0
    assert abs(off) <= 0.05 + 1e-9 and not math.isclose(off, 0.5)


def test_int_commands_off_by_default():
    assert KeepawayParams().ut_int_commands is False
    assert physics_preset("server19").min_dash_power == 0.0
