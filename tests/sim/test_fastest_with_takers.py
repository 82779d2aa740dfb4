"""Who of the keepers goes for the ball when a taker gets it first (KeepawayParams.
ut_fastest_with_takers, WorldModel::createInterceptFeatures); scenes computed by hand."""

import numpy as np

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim import layout as L
from keepaway_sim.cycle import unpack_world
from keepaway_sim.params import pack_params
from keepaway_sim.physics import DEG
from keepaway_sim.skills import (KEEPER_SIDE, ut_fastest_keeper_with_takers, ut_fastest_to_ball,
                                 ut_intercept)

TASK = TaskConfig(3, 2, 20.0, "v9")


def _scene(taker_x=2.0, taker_y=0.8):
    # A pass along +x from the origin at 2.0 m/cycle (v9: decay 0.94, kickable 1.085 m,
    # player speed max 1.2). Keeper 0 at (20, 0) faces the ball (body 180): the ball reaches
    # it around cycle 8. Keeper 1 at (2, -3) faces +y, keeper 2 at (-8, 8) far behind. Taker 3
    # at (2, 0.8) is 0.8 m from the ball's position after one cycle, (2, 0): it gets the ball
    # at t = 1 (0 cycles, within kickable), when no keeper can (keeper 1: 3 m / 1.2 > 2).
    pos = np.array([[20.0, 0.0], [2.0, -3.0], [-8.0, 8.0], [taker_x, taker_y], [-9.0, -9.0],
                    [0.0, 0.0]])
    vel = np.zeros_like(pos)
    vel[5] = (2.0, 0.0)
    body = np.array([180.0 * DEG, 90.0 * DEG, 0.0, 0.0, 0.0])
    return pos, vel, body


def test_the_keeper_fastest_to_where_the_taker_gets_the_ball_goes():
    pr = pack_params(TASK, keepaway=KeepawayParams(ut_fastest_with_takers=True))
    pos, vel, body = _scene()
    # without the takers: keeper 0, the first keeper the rolling ball reaches
    assert ut_fastest_to_ball(0, 3, 2, pos, vel, body, 5, pr)[0] == 0
    # with them (keeper 2's view): the keeper fastest to (2, 0). Keeper 1 faces it, 3 m away:
    # full-power dashes from rest (predictNrCyclesForDistance) move 0.6, 0.84, 0.936 m, i.e.
    # 2.376 m in 3 cycles, leaving 0.624 m < 1.085 m; keeper 0 needs about 17 m (> 3 cycles);
    # keeper 2 is skipped (12.8 m / 1.2 is not below 3).
    assert ut_fastest_keeper_with_takers(3, 2, 2, pos, vel, body, 5, pr) == (1, 3)


def test_without_a_taker_in_the_way_the_answer_is_unchanged():
    pr = pack_params(TASK, keepaway=KeepawayParams(ut_fastest_with_takers=True))
    pos, vel, body = _scene(taker_x=-9.0, taker_y=9.0)
    k, t = ut_fastest_to_ball(0, 3, 2, pos, vel, body, 5, pr)
    assert k == 0 and 2 <= t < 30
    assert ut_fastest_keeper_with_takers(3, 2, 2, pos, vel, body, 5, pr) == (k, t)


def _keeper1_command(on: bool):
    beh = KeepawayParams(perception="full", ut_fastest_with_takers=on)
    game = KeepawayGame(TASK, seed=1, behaviour=beh)
    pos, vel, body = _scene()
    game.set_world(pos, vel, body)
    assert game.deciding_keepers() == []
    game.step({})
    w = unpack_world(game._fw, game._iw, 3, 2)
    return w[13][1], w[8][1], w[9][1]


def test_the_switch_sends_keeper_1_to_intercept():
    pr = pack_params(TASK, keepaway=KeepawayParams(perception="full",
                                                  ut_fastest_with_takers=True))
    pos, vel, body = _scene()
    ct = np.zeros(5, dtype=np.int64)
    a1 = np.zeros(5)
    a2 = np.zeros(5)
    ut_intercept(1, KEEPER_SIDE, 3, pos, vel, body, ct, a1, a2, 5, pr)
    assert _keeper1_command(True) == (ct[1], a1[1], a2[1])  # keeper 1 intercepts
    assert _keeper1_command(False) != (ct[1], a1[1], a2[1])  # keeper 1 gets open


def test_off_by_default():
    assert KeepawayParams().ut_fastest_with_takers is False
    assert pack_params(TASK)[L.UT_FASTEST_WITH_TAKERS] == 0.0
