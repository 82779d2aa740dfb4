"""Per-cycle fixed behaviour of every player: keepers' macro actions and roles, the takers' policy.

Follows the UT Keepaway players (KeepawayPlayer::keeper/taker). Keepers: a deciding keeper
executes its macro action (0 = HoldBall, k = PassBall to the k-th closest teammate) and a passer
follows its pass through; otherwise the keeper that reaches the ball soonest intercepts and the
others GetOpen for a pass from where it will get the ball. Takers: the taker closest to the ball
holds it when it can kick it; with more than two takers, all but the two closest to the ball
mark the most open keeper; a taker leaves a ball another taker controls alone, runs at a ball a
keeper controls, and otherwise intercepts.

The KeepawayParams ut_* switches (on by default) replace these simplified skills by the UT
players' own (skills.py, KeepawayPlayer.cc): kickTo passes, holdBall, the iterative
interception and its "fastest teammate", follow-through only while the passer keeps the ball
kickable on consecutive cycles, and the UT taker policy.

Every player acts on its own world model (perception.py): keeper_commands and taker_commands
run the logic on each player's row of wpos/wvel/wbody and keep that player's command.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.perception import BALL_CONF_THR
from keepaway_sim.physics import CMD_NONE, DEG, norm_angle
from keepaway_sim.referee import kickable
from keepaway_sim.skills import (KEEPER_SIDE, TAKER_SIDE, face_point, get_open, go_to_point,
                                 hold_ball, intercept, pass_ball, ut_ball_after, ut_cycles_to_ball,
                                 ut_fastest_keeper_with_takers, ut_fastest_to_ball,
                                 ut_get_open, ut_hold_ball, ut_intercept,
                                 ut_kick_to, ut_mark_most_open, ut_turn_body_to_point)
from keepaway_sim.state_vars import sort_by_distance

TAKER_TURN_AT_HELD_BALL = 30.0 * DEG
SEARCH_TURN = 60.0 * DEG  # BasicPlayer::searchBall


@njit(cache=True)
def _search_ball(a, ball, pos, vel, body, pr, ctype, carg1, carg2):
    """BasicPlayer::searchBall (its first call in 3 cycles): turnBodyToPoint 60 degrees off the
    body, to the side (isAngInInterval(ball, body, body + 180)) where the believed ball lies."""
    rel = norm_angle(math.atan2(pos[ball, 1] - pos[a, 1], pos[ball, 0] - pos[a, 0]) - body[a])
    ang = body[a] + (SEARCH_TURN if 0.0 < rel < math.pi else -SEARCH_TURN)
    ut_turn_body_to_point(a, pos[a, 0] + math.cos(ang), pos[a, 1] + math.sin(ang), 1, pos, vel,
                          body, ctype, carg1, carg2, pr)


@njit(cache=True, inline="always")
def _searching(a, ball, wconf, pr):
    """KeepawayParams.ut_reset_episode: player a does not know where the ball is (the UT keeper
    and taker search it below ball_conf_thr before anything else)."""
    return pr[L.UT_RESET_EPISODE] > 0.0 and wconf[a, ball] < BALL_CONF_THR


@njit(cache=True)
def _keeper_pass(i, a, n, m, pos, vel, body, ist, pr, ctype, carg1, carg2):
    """PassBall(a) by keeper i to its a-th closest teammate (UT kickTo or the simplified kick)."""
    ball = n + m
    mates = np.empty(n, dtype=np.int64)
    sort_by_distance(pos, i, 0, n, i, mates)
    target = mates[a - 1]
    ist[L.PASSER] = i
    if pr[L.UT_PASS] > 0.0:
        # KeepawayPlayer::interpretKeeperAction: directPass(teammate position, PASS_NORMAL)
        ut_kick_to(i, pos[target, 0], pos[target, 1], pr[L.PASS_END_SPEED], n, m, pos, vel, body,
                   ctype, carg1, carg2, ball, pr)
    else:
        pass_ball(i, target, pos, vel, body, ctype, carg1, carg2, ball, pr)
    # UT follows through with the action (re-sorting the teammates); else with the target
    ist[L.PASS_TARGET] = a if pr[L.UT_FOLLOW_THROUGH] > 0.0 else target


@njit(cache=True, inline="always")
def _keeper_hold(i, n, m, pos, vel, body, pr, ctype, carg1, carg2):
    """HoldBall by keeper i."""
    if pr[L.UT_HOLD] > 0.0:
        ut_hold_ball(i, n, m, pr[L.HOLD_KICK_RATIO], KEEPER_SIDE, pos, vel, body, ctype, carg1,
                     carg2, n + m, pr)
    else:
        hold_ball(i, n, m, pr[L.HOLD_KICK_RATIO], pos, vel, body, ctype, carg1, carg2, n + m, pr)


@njit(cache=True)
def _keeper_commands_view(pos, vel, body, ist, actions, n, m, pr, ctype, carg1, carg2, only):
    """Commands of the keepers as one world view (pos, vel, body) has them; records each
    decision's cycle. actions[i] < 0 means HoldBall. only < 0: every keeper's; only >= 0 (UT
    interception only): just keeper ``only``'s command and bookkeeping (another decider's pass
    still takes the passer role first, as in the full run), the same values at a fraction of
    the cost."""
    ball = n + m
    dec = L.LAST_DEC + n
    any_decider = False
    for i in range(n):
        if ist[dec + i] == 1:
            any_decider = True
            a = actions[i]
            if only >= 0 and i != only:
                if 0 < a < n:
                    ist[L.PASSER] = i
                continue
            if a <= 0 or a >= n:
                _keeper_hold(i, n, m, pos, vel, body, pr, ctype, carg1, carg2)
            else:
                _keeper_pass(i, a, n, m, pos, vel, body, ist, pr, ctype, carg1, carg2)
            ist[L.LAST_DEC + i] = ist[L.CYCLE]
    p = ist[L.PASSER]
    if p >= 0 and (only < 0 or p == only) and ctype[p] == CMD_NONE and kickable(pos, p, ball,
                                                                                pr):
        if pr[L.UT_FOLLOW_THROUGH] > 0.0:
            _keeper_pass(p, ist[L.PASS_TARGET], n, m, pos, vel, body, ist, pr, ctype, carg1,
                         carg2)
        else:
            pass_ball(p, ist[L.PASS_TARGET], pos, vel, body, ctype, carg1, carg2, ball, pr)
        any_decider = True
    if pr[L.UT_INTERCEPT] > 0.0:
        if only < 0:
            _ut_keepers_without_ball(pos, vel, body, ist, n, m, pr, ctype, carg1, carg2)
        elif ctype[only] == CMD_NONE and ist[dec + only] != 1:
            _ut_keeper_without_ball(only, pos, vel, body, n, m, pr, ctype, carg1, carg2,
                                    np.full(n, -1, dtype=np.int64))
        return
    chaser = -1
    fx = pos[ball, 0]  # where the next pass will come from
    fy = pos[ball, 1]
    if not any_decider:
        best = 1e18
        for i in range(n):
            if i == p:
                continue
            t, x, y = intercept(i, pos, vel, body, ball, pr)
            if t < best:
                best = t
                chaser = i
                fx = x
                fy = y
    for i in range(n):
        if ctype[i] != CMD_NONE or ist[dec + i] == 1:
            continue
        if i == chaser:
            if not go_to_point(i, fx, fy, 0.3, pos, vel, body, ctype, carg1, carg2, pr):
                face_point(i, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
        else:
            _get_open(i, n, m, fx, fy, pos, vel, body, ctype, carg1, carg2, pr)


@njit(cache=True, inline="always")
def _get_open(i, n, m, fx, fy, pos, vel, body, ctype, carg1, carg2, pr):
    if pr[L.UT_MOVE] > 0.0:
        ut_get_open(i, n, m, fx, fy, pos, vel, body, ctype, carg1, carg2, pr)
    else:
        get_open(i, n, m, fx, fy, pos, vel, body, ctype, carg1, carg2, pr)


@njit(cache=True)
def _ut_keepers_without_ball(pos, vel, body, ist, n, m, pr, ctype, carg1, carg2):
    """_ut_keeper_without_ball for every keeper without a command yet (one world: the
    fastest keeper's cycles to the ball are predicted once)."""
    dec = L.LAST_DEC + n
    to_ball = np.full(n, -1, dtype=np.int64)
    for i in range(n):
        if ctype[i] == CMD_NONE and ist[dec + i] != 1:
            _ut_keeper_without_ball(i, pos, vel, body, n, m, pr, ctype, carg1, carg2, to_ball)


@njit(cache=True)
def _ut_keeper_without_ball(i, pos, vel, body, n, m, pr, ctype, carg1, carg2, to_ball):
    """KeepawayPlayer::keeper without the ball, from the world keeper i acts on: it predicts
    which keeper reaches the ball first (itself simulated in full); if itself, it intercepts,
    else it gets open for a pass from where the fastest will get the ball (keeperSupport).
    to_ball[k]: keeper k's ut_cycles_to_ball in this world if known, else -1 (filled in)."""
    ball = n + m
    if pr[L.UT_FASTEST_WITH_TAKERS] > 0.0:
        fastest, _ = ut_fastest_keeper_with_takers(n, m, i, pos, vel, body, ball, pr)
    else:
        fastest, _ = ut_fastest_to_ball(0, n, i, pos, vel, body, ball, pr)
    if fastest == i:
        ut_intercept(i, KEEPER_SIDE, n, pos, vel, body, ctype, carg1, carg2, ball, pr)
        return
    if fastest < 0:
        c = 101
    else:
        if to_ball[fastest] < 0:
            to_ball[fastest] = ut_cycles_to_ball(fastest, pos, vel, body, ball, pr)
        c = to_ball[fastest]
    fx, fy = ut_ball_after(c, pos, vel, ball, pr)
    _get_open(i, n, m, fx, fy, pos, vel, body, ctype, carg1, carg2, pr)


@njit(cache=True)
def most_open_keeper(pos, n, m, exclude):
    """Keeper (other than ``exclude``) whose closest taker is farthest away."""
    best = -1.0
    k = -1
    for i in range(n):
        if i == exclude:
            continue
        o = 1e18
        for j in range(n, n + m):
            o = min(o, (pos[i, 0] - pos[j, 0]) ** 2 + (pos[i, 1] - pos[j, 1]) ** 2)
        if o > best:
            best = o
            k = i
    return k


@njit(cache=True)
def _taker_commands_view(pos, vel, body, n, m, pr, ctype, carg1, carg2, only):
    """Commands of the takers (module docstring) as one world view has them: every taker's
    (only < 0) or, for the UT takers (whose commands do not depend on each other's), just
    taker ``only``'s."""
    if pr[L.UT_TAKERS] > 0.0:
        if only < 0:
            _ut_taker_commands(pos, vel, body, n, m, pr, ctype, carg1, carg2)
        else:
            _ut_taker(only, pos, vel, body, n, m, pr, ctype, carg1, carg2)
        return
    ball = n + m
    order = np.empty(m, dtype=np.int64)
    sort_by_distance(pos, ball, n, m, -1, order)
    n_int = int(pr[L.N_INTERCEPTORS])
    # the keeper nearest the ball stands in for the UT "fastest keeper" (the one with the ball)
    near = 0
    best = 1e18
    for i in range(n):
        d = (pos[i, 0] - pos[ball, 0]) ** 2 + (pos[i, 1] - pos[ball, 1]) ** 2
        if d < best:
            best = d
            near = i
    marked = -2
    keeper_has = kickable(pos, near, ball, pr)
    first = order[0]
    first_alone = kickable(pos, first, ball, pr) and best > (
        (pos[first, 0] - pos[ball, 0]) ** 2 + (pos[first, 1] - pos[ball, 1]) ** 2)
    for rank in range(m):
        j = order[rank]
        if rank == 0 and kickable(pos, j, ball, pr):
            _taker_hold(j, n, pos, vel, body, pr, ctype, carg1, carg2, ball)
        elif rank >= n_int and n > 1:
            if marked == -2:
                marked = most_open_keeper(pos, n, m, near)
            dx = pos[ball, 0] - pos[marked, 0]
            dy = pos[ball, 1] - pos[marked, 1]
            d = max(math.sqrt(dx * dx + dy * dy), 1e-9)
            r = pr[L.MARK_DIST] / d
            if not go_to_point(j, pos[marked, 0] + r * dx, pos[marked, 1] + r * dy, 0.5, pos, vel,
                               body, ctype, carg1, carg2, pr):
                face_point(j, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
        elif first_alone:
            # a fellow taker controls the ball and is the closest player to it: leave it alone
            face_point(j, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
        elif keeper_has:
            # a keeper controls the ball: run at it, tolerating 30 degrees (UT moveToPos(ball, 30))
            if not go_to_point(j, pos[ball, 0], pos[ball, 1], 0.3, pos, vel, body, ctype, carg1,
                               carg2, pr, TAKER_TURN_AT_HELD_BALL):
                face_point(j, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
        else:
            _taker_intercept(j, n, pos, vel, body, pr, ctype, carg1, carg2, ball)


@njit(cache=True, inline="always")
def _taker_hold(j, n, pos, vel, body, pr, ctype, carg1, carg2, ball):
    """holdBall(0.3) by taker j."""
    if pr[L.UT_HOLD] > 0.0:
        ut_hold_ball(j, 0, n, pr[L.TAKER_HOLD_KICK_RATIO], TAKER_SIDE, pos, vel, body, ctype,
                     carg1, carg2, ball, pr)
    else:
        hold_ball(j, 0, n, pr[L.TAKER_HOLD_KICK_RATIO], pos, vel, body, ctype, carg1, carg2,
                  ball, pr)


@njit(cache=True, inline="always")
def _taker_intercept(j, n, pos, vel, body, pr, ctype, carg1, carg2, ball):
    """intercept(false) by taker j (n keepers)."""
    if pr[L.UT_INTERCEPT] > 0.0:
        ut_intercept(j, TAKER_SIDE, n, pos, vel, body, ctype, carg1, carg2, ball, pr)
    else:
        t, x, y = intercept(j, pos, vel, body, ball, pr)
        if not go_to_point(j, x, y, 0.3, pos, vel, body, ctype, carg1, carg2, pr):
            face_point(j, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)


@njit(cache=True, inline="always")
def _ut_taker_commands(pos, vel, body, n, m, pr, ctype, carg1, carg2):
    """KeepawayPlayer::taker for every taker (_ut_taker)."""
    for j in range(n, n + m):
        _ut_taker(j, pos, vel, body, n, m, pr, ctype, carg1, carg2)


@njit(cache=True)
def _ut_taker(j, pos, vel, body, n, m, pr, ctype, carg1, carg2):
    """KeepawayPlayer::taker for taker j, from the world (pos, vel, body) it acts on: the taker
    closest to the ball holds it when kickable; with more than n_interceptors takers, the ones
    not among the closest to the ball mark the most open keeper (by the pass-lane cone from the
    fastest keeper); a taker faces a ball another taker controls as the closest player to it;
    otherwise it intercepts."""
    ball = n + m
    # j's place in sort_by_distance(pos, ball, n, m, -1, order) (stable: ties by index)
    dj = (pos[j, 0] - pos[ball, 0]) ** 2 + (pos[j, 1] - pos[ball, 1]) ** 2
    rank = 0
    for q in range(n, n + m):
        dq = (pos[q, 0] - pos[ball, 0]) ** 2 + (pos[q, 1] - pos[ball, 1]) ** 2
        if dq < dj or (dq == dj and q < j):
            rank += 1
    n_int = int(pr[L.N_INTERCEPTORS])
    if rank == 0 and kickable(pos, j, ball, pr):
        _taker_hold(j, n, pos, vel, body, pr, ctype, carg1, carg2, ball)
        return
    if m > n_int and rank >= n_int:
        with_ball, _ = ut_fastest_to_ball(0, n, -1, pos, vel, body, ball, pr)
        ut_mark_most_open(j, max(with_ball, 0), n, m, TAKER_SIDE, pos, vel, body, ctype, carg1,
                          carg2, pr)
        return
    closest = 0  # the closest player of all to the ball
    best = 1e18
    for q in range(n + m):
        d = (pos[q, 0] - pos[ball, 0]) ** 2 + (pos[q, 1] - pos[ball, 1]) ** 2
        if d < best:
            best = d
            closest = q
    if closest >= n and closest != j and kickable(pos, closest, ball, pr):
        ut_turn_body_to_point(j, pos[ball, 0] + vel[ball, 0], pos[ball, 1] + vel[ball, 1], 1,
                              pos, vel, body, ctype, carg1, carg2, pr)
    elif pr[L.TAKER_RUSH_HELD_BALL] > 0.0 and closest < n and kickable(pos, closest, ball, pr):
        # KeepawayParams.taker_rush_held_ball (not UT, see there)
        if not go_to_point(j, pos[ball, 0], pos[ball, 1], 0.3, pos, vel, body, ctype, carg1,
                           carg2, pr, TAKER_TURN_AT_HELD_BALL):
            face_point(j, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
    else:
        _taker_intercept(j, n, pos, vel, body, pr, ctype, carg1, carg2, ball)


@njit(cache=True)
def keeper_commands(wpos, wvel, wbody, wconf, ist, actions, n, m, pr, ctype, carg1, carg2):
    """Commands of all keepers, each from its own world model (row i of wpos, wvel, wbody;
    perception.py): keeper i's command and decision bookkeeping come from the keeper logic run
    on i's view. With full-state perception every view is the truth: one run."""
    if pr[L.PERCEPTION] == L.PERCEPTION_FULL:
        _keeper_commands_view(wpos[0], wvel[0], wbody[0], ist, actions, n, m, pr, ctype, carg1,
                              carg2, -1)
        return
    p = n + m
    ist0 = ist.copy()
    last = np.empty(n, dtype=np.int64)
    passer = ist0[L.PASSER]
    target = ist0[L.PASS_TARGET]
    c = np.zeros(p, dtype=np.int64)
    a1 = np.zeros(p)
    a2 = np.zeros(p)
    for i in range(n):
        only = i if pr[L.UT_INTERCEPT] > 0.0 else -1
        ist[:] = ist0
        c[:] = 0
        a1[:] = 0.0
        a2[:] = 0.0
        if _searching(i, p, wconf, pr):  # decides nothing: ist stays ist0
            _search_ball(i, p, wpos[i], wvel[i], wbody[i], pr, c, a1, a2)
        else:
            _keeper_commands_view(wpos[i], wvel[i], wbody[i], ist, actions, n, m, pr, c, a1,
                                  a2, only)
        ctype[i] = c[i]
        carg1[i] = a1[i]
        carg2[i] = a2[i]
        last[i] = ist[L.LAST_DEC + i]
        if ist[L.PASSER] == i and (ist0[L.PASSER] != i
                                   or ist[L.PASS_TARGET] != ist0[L.PASS_TARGET]):
            passer = i
            target = ist[L.PASS_TARGET]
    ist[:] = ist0
    for i in range(n):
        ist[L.LAST_DEC + i] = last[i]
    ist[L.PASSER] = passer
    ist[L.PASS_TARGET] = target


@njit(cache=True)
def taker_commands(wpos, wvel, wbody, wconf, n, m, pr, ctype, carg1, carg2):
    """Commands of all takers, each from its own world model (one run if full-state)."""
    if pr[L.PERCEPTION] == L.PERCEPTION_FULL:
        _taker_commands_view(wpos[n], wvel[n], wbody[n], n, m, pr, ctype, carg1, carg2, -1)
        return
    p = n + m
    c = np.zeros(p, dtype=np.int64)
    a1 = np.zeros(p)
    a2 = np.zeros(p)
    for j in range(n, p):
        c[:] = 0
        a1[:] = 0.0
        a2[:] = 0.0
        if _searching(j, p, wconf, pr):
            _search_ball(j, p, wpos[j], wvel[j], wbody[j], pr, c, a1, a2)
        else:
            _taker_commands_view(wpos[j], wvel[j], wbody[j], n, m, pr, c, a1, a2, j)
        ctype[j] = c[j]
        carg1[j] = a1[j]
        carg2[j] = a2[j]
