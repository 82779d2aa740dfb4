"""The UT players' say / hear messages (KeepawayParams.ut_say_hear, hear.py): a pass receiver that
does not see the ball in the cycle after the kick believes the passer's own prediction of it, as
the UT encoding decodes it; scenes and expected values computed by hand here."""

import dataclasses
import math

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim import layout as L
from keepaway_sim.cycle import unpack_world
from keepaway_sim.hear import encode_v, encode_x, encode_y, hear_ball
from keepaway_sim.perception import LOC_BALL_CHG, LOC_RNG, LOC_SIZE, sees_now
from keepaway_sim.physics import CMD_KICK, DEG

TASK = TaskConfig(3, 2, 20.0, "server19")


def _decoded(v, offset, span):
    """SayMsgDataTypes.h by hand: floor((v + offset) / span * 73) / 73 * span - offset."""
    return math.floor((v + offset) / span * 73) / 73 * span - offset


def test_the_encoding_rounds_down_to_one_of_73_characters():
    for x in (-9.3, -0.01, 0.0, 1.0, 7.77, 19.9):
        assert encode_x(x) == pytest.approx(_decoded(x, 53.0, 106.0), abs=1e-5)
        assert encode_y(x) == pytest.approx(_decoded(x, 34.0, 68.0), abs=1e-5)
    for v in (-2.1, -0.3, 0.0, 0.04, 1.93):
        assert encode_v(v) == pytest.approx(_decoded(v, 2.7, 5.4), abs=1e-5)
    assert encode_v(3.0) == pytest.approx(72 / 73 * 5.4 - 2.7, abs=1e-5)  # the last character
    assert encode_x(-60.0) == pytest.approx(-53.0)


def _hearer(chg, conf, ball=(8.0, 0.0), ball_vel=(0.0, 0.0)):
    """One hearer (player 0 of 1 + ball) at the origin, at cycle 20."""
    wpos = np.zeros((1, 2, 2))
    wvel = np.zeros((1, 2, 2))
    wpos[0, 1] = ball
    wvel[0, 1] = ball_vel
    wconf = np.array([[1.0, conf]])
    wloc = np.zeros((1, LOC_SIZE))
    wloc[0, LOC_BALL_CHG] = chg
    return wpos, wvel, wconf, wloc


def test_a_heard_ball_replaces_only_an_old_or_wrong_belief_beyond_3_m():
    # a ball said one cycle ago (cycleno 1) at (10, 0) rolling at 1 m/cycle: rolled to (11, 0),
    # 0.94 m/cycle; the hearer's ball at (8, 0), still
    args = (20, 1, 10.0, 0.0, 1.0, 0.0)
    w = _hearer(chg=19, conf=1.0)  # change information 1 cycle old: not older than cycleno
    assert not hear_ball(0, *w, *args)
    w = _hearer(chg=18, conf=0.98)  # 2 cycles old and 0.94 m/cycle off: taken
    assert hear_ball(0, *w, *args)
    assert w[0][0, 1] == pytest.approx((11.0, 0.0))
    assert w[1][0, 1] == pytest.approx((0.94, 0.0))
    assert w[2][0, 1] == pytest.approx(0.98)
    w = _hearer(chg=18, conf=0.98, ball_vel=(0.8, 0.0))  # only 0.14 off, 3 cycles: kept
    assert not hear_ball(0, *w, *args)
    w = _hearer(chg=16, conf=0.96, ball_vel=(0.8, 0.0))  # older than 3 cycles: taken
    assert hear_ball(0, *w, *args)
    w = _hearer(chg=10, conf=0.9, ball=(2.5, 0.0))  # within 3 m: never
    assert not hear_ball(0, *w, *args)


def _pass(say_hear: bool):
    """Keeper 0 at the origin passes (action 1) a ball 0.6 m in front of it to keeper 1, 7 m
    away; keeper 1 does not see in the next cycle and hears keeper 0 (its drand48 state 0 draws
    11 / 2**48). Returns keeper 1's ball belief, keeper 0's kick and the true ball."""
    beh = KeepawayParams(perception="server", ut_say_hear=say_hear)
    game = KeepawayGame(TASK, seed=3, behaviour=beh)
    (_, _, _, _, _, _, _, _, carg1, carg2, ist, _, wphase, ctype, wloc) = unpack_world(
        game._fw, game._iw, 3, 2)
    ist[L.TOTAL_CYCLES] = 10
    pos = np.array([[0.0, 0.0], [7.0, 1.0], [0.0, -9.0], [-8.0, 8.0], [-8.0, -8.0],
                    [0.6, 0.0]])
    body = np.array([0.0, 180.0 * DEG, 90.0 * DEG, 0.0, 0.0])
    game.set_world(pos, None, body)
    wphase[1] = 0
    assert not sees_now(0, 11)
    wloc[1, LOC_RNG] = 0.0
    assert game.deciding_keepers() == [0]
    game.step({0: 1})
    assert ctype[0] == CMD_KICK
    wm = game.world_model(1)
    return wm, (carg1[0], carg2[0]), game.positions()[5]


def test_a_pass_receiver_believes_the_passers_prediction_it_heard():
    wm, (power, kdir), ball = _pass(True)
    assert math.hypot(ball[0], ball[1]) > 1.085 + 0.2  # the kick sent the ball away
    # keeper 0's prediction (predictBallInfoAfterCommand), its world model the true scene:
    # rcssserver kick rate 0.027 * (1 - 0.25 * 0 / pi - 0.25 * (0.6 - 0.385) / 0.7)
    rate = 0.027 * (1.0 - 0.25 * (0.6 - 0.3 - 0.085) / 0.7)
    vx = rate * power * math.cos(kdir * DEG)
    vy = rate * power * math.sin(kdir * DEG)
    s = math.hypot(vx, vy)
    if s > 3.0:
        vx, vy = vx * 3.0 / s, vy * 3.0 / s
    px, py = 0.6 + vx, vy
    expect = (_decoded(px, 53.0, 106.0), _decoded(py, 34.0, 68.0),
              _decoded(0.94 * vx, 2.7, 5.4), _decoded(0.94 * vy, 2.7, 5.4))
    got = (*wm["pos"][5], *wm["vel"][5])
    assert got == pytest.approx(expect, abs=1e-5)
    assert wm["conf"][5] == pytest.approx(0.99)  # cycleno 0: confidence 1 - 1 / 100


def test_without_the_switch_the_receiver_still_believes_the_ball_held():
    wm, _, _ = _pass(False)
    assert wm["pos"][5] == pytest.approx((0.6, 0.0), abs=1e-9)
    assert wm["vel"][5] == pytest.approx((0.0, 0.0), abs=1e-9)


def test_the_switch_is_a_keepaway_param():
    assert KeepawayParams().ut_say_hear is False
    assert dataclasses.replace(KeepawayParams(), ut_say_hear=True).ut_say_hear is True
