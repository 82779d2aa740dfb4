"""The reset as the server and the UT players do it: bodies left as they were (Player::place),
world models that forget (WorldModel::resetEpisode) and the players who then search the ball."""

import math

import numpy as np

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig, layout as L
from keepaway_sim.behaviour import _search_ball
from keepaway_sim.params import pack_params, physics_preset
from keepaway_sim.perception import BALL_CONF_THR, mark_deciders, sees_now
from keepaway_sim.physics import CMD_TURN

DEG = math.pi / 180.0
TASK = TaskConfig(3, 2)


def _play_to_end(game, limit=2000):
    for _ in range(limit):
        game.step({k: 0 for k in game.deciding_keepers()})
        if game.done:
            return
    raise AssertionError("episode did not end")


def _bodies(game):
    snap = game.snapshot()
    return np.concatenate([snap["keeper_body"], snap["taker_body"]])


def _facing_ball(game):
    pos = game.positions()
    ball = pos[-1]
    return np.arctan2(ball[1] - pos[:-1, 1], ball[0] - pos[:-1, 0])


def test_the_reset_leaves_body_angles_as_player_place_does():
    game = KeepawayGame(TASK, seed=3, behaviour=KeepawayParams(reset_keeps_body=True))
    assert np.allclose(_bodies(game), _facing_ball(game))  # the first placement faces the ball
    for _ in range(3):
        _play_to_end(game)
        before = _bodies(game)
        old = game.positions()
        game.reset()
        assert np.array_equal(_bodies(game), before)
        assert not np.allclose(game.positions(), old)
        assert not np.allclose(_bodies(game), _facing_ball(game), atol=1e-3)
        snap = game.snapshot()
        assert not snap["keeper_vel"].any() and not snap["taker_vel"].any()
    off = KeepawayGame(TASK, seed=3)
    _play_to_end(off)
    off.reset()
    assert np.allclose(_bodies(off), _facing_ball(off))


def _scene_params(**kw):
    beh = KeepawayParams(perception="server", ut_reset_episode=True, **kw)
    return pack_params(TASK, physics_preset("v9"), beh)


def _search(body, ball_xy, vel=(0.0, 0.0)):
    pr = _scene_params()
    p = TASK.n_players
    pos = np.zeros((p + 1, 2))
    pos[p] = ball_xy
    v = np.zeros((p + 1, 2))
    v[0] = vel
    bodies = np.zeros(p)
    bodies[0] = body
    ctype = np.zeros(p, dtype=np.int64)
    c1 = np.zeros(p)
    c2 = np.zeros(p)
    _search_ball(0, p, pos, v, bodies, pr, ctype, c1, c2)
    return int(ctype[0]), float(c1[0])


def test_search_ball_turns_sixty_degrees_towards_the_believed_ball():
    # BasicPlayer::searchBall at rest: turnBodyToPoint(body +- 60): (turn +-60) in degrees
    cases = [(0.0, (0.0, 5.0), 60.0), (0.0, (0.0, -5.0), -60.0), (0.0, (-5.0, 0.01), 60.0),
             (0.0, (-5.0, -0.01), -60.0), (90 * DEG, (5.0, 0.0), -60.0),
             (90 * DEG, (-5.0, 0.0), 60.0)]
    for body, ball, want in cases:
        cmd, moment = _search(body, ball)
        assert cmd == CMD_TURN
        assert math.isclose(moment, want, abs_tol=1e-9), (body, ball, moment)
    # moving, the moment grows by 1 + inertia_moment * speed (getAngleForTurn), clipped to 180
    _, moving = _search(0.0, (0.0, 5.0), vel=(0.1, 0.0))
    assert 60.0 * 1.4 < moving <= 180.0


def test_a_keeper_that_does_not_know_the_ball_does_not_decide():
    pr = _scene_params()
    n, m = TASK.n_keepers, TASK.n_takers
    p = n + m
    wpos = np.zeros((p, p + 1, 2))
    wpos[:, p] = (0.5, 0.0)  # every keeper believes the ball kickable (keepers at the origin)
    wconf = np.ones((p, p + 1))
    wconf[1, p] = BALL_CONF_THR - 0.01
    ist = np.zeros(L.ist_size(n), dtype=np.int64)
    ist[L.PASSER] = -1
    mark_deciders(ist, wpos, wconf, n, m, pr)
    assert list(ist[L.decide_offset(n):L.decide_offset(n) + n]) == [1, 0, 1]
    pr_off = pack_params(TASK, physics_preset("v9"), KeepawayParams(perception="server"))
    mark_deciders(ist, wpos, wconf, n, m, pr_off)
    assert list(ist[L.decide_offset(n):L.decide_offset(n) + n]) == [1, 1, 1]


def test_world_models_forget_at_a_reset_and_the_players_without_a_see_search():
    beh = KeepawayParams(perception="server", ut_reset_episode=True)
    game = KeepawayGame(TASK, seed=5, behaviour=beh)
    p = TASK.n_players
    phases = game._wm[4]
    searched = seeing = 0
    for _ in range(6):
        _play_to_end(game)
        game.reset()
        t = game.total_cycles
        body0 = _bodies(game)
        blind = []
        for a in range(p):
            conf = game.world_model(a)["conf"]
            others = np.delete(conf, a)
            if sees_now(phases[a], t):
                # seen again (a player beyond 20 m may come without its number: not mapped
                # onto a forgotten one, so it stays at 0)
                assert conf[p] == 1.0 and np.all(np.isin(others, (0.0, 1.0)))
                seeing += 1
            else:
                assert np.all(others == 0.0)  # time last seen -1 (Object::getConfidence 0)
                blind.append(a)
        assert not set(blind) & set(game.deciding_keepers())
        wm_ball = [game.world_model(a)["pos"][p] for a in blind]
        wm_self = [game.world_model(a)["pos"][a] for a in blind]
        wm_body = [game.world_model(a)["body"][a] for a in blind]
        game.step({k: 0 for k in game.deciding_keepers()})
        turned = (_bodies(game) - body0 + math.pi) % (2 * math.pi) - math.pi
        for a, ball, me, bd in zip(blind, wm_ball, wm_self, wm_body):
            rel = (math.atan2(ball[1] - me[1], ball[0] - me[0]) - bd + math.pi) % (
                2 * math.pi) - math.pi
            side = 1.0 if 0.0 < rel < math.pi else -1.0
            # a 60-degree moment at rest, times the server's turn noise (1 +- player_rand)
            assert 54 * DEG - 1e-9 <= side * turned[a] <= 66 * DEG + 1e-9, (a, rel, turned[a])
            searched += 1
    assert searched >= 3 and seeing >= 10


def test_the_reset_switches_change_play_and_stay_reproducible():
    beh = KeepawayParams(perception="server", reset_keeps_body=True, ut_reset_episode=True)
    runs = []
    for b in (beh, beh, KeepawayParams(perception="server")):
        game = KeepawayGame(TASK, seed=(2, 1), behaviour=b)
        lengths = []
        while len(lengths) < 8:
            _play_to_end(game)
            lengths.append(game.cycle)
            game.reset()
        runs.append((lengths, game.positions()))
    assert runs[0][0] == runs[1][0] and np.array_equal(runs[0][1], runs[1][1])
    assert runs[0][0] != runs[2][0]
