"""Per-cycle fixed behaviour of every player: keepers' macro actions and roles, the takers' policy.

Follows the UT Keepaway players (KeepawayPlayer::keeper/taker). Keepers: a deciding keeper
executes its macro action (0 = HoldBall, k = PassBall to the k-th closest teammate) and a passer
follows its pass through; otherwise the keeper that reaches the ball soonest intercepts and the
others GetOpen for a pass from where it will get the ball. Takers: the taker closest to the ball
holds it when it can kick it; with more than two takers, all but the two closest to the ball
mark the most open keeper; a taker leaves a ball another taker controls alone, runs at a ball a
keeper controls, and otherwise intercepts. Every player acts on its own world model
(perception.py): row a of wpos/wvel/wbody/wconf, passed to the skills as their pos/vel/body.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.physics import CMD_NONE, DEG
from keepaway_sim.referee import kickable
from keepaway_sim.skills import face_point, get_open, go_to_point, hold_ball, intercept, pass_ball
from keepaway_sim.state_vars import sort_by_distance

TAKER_TURN_AT_HELD_BALL = 30.0 * DEG


@njit(cache=True)
def keeper_commands(wpos, wvel, wbody, wconf, ist, actions, n, m, pr, ctype, carg1, carg2):
    """Commands of all keepers, each from its own world model (row i of wpos, wvel, wbody,
    wconf); records each decision's cycle. actions[i] < 0 means HoldBall."""
    ball = n + m
    dec = L.LAST_DEC + n
    mates = np.empty(n, dtype=np.int64)
    any_decider = False
    for i in range(n):
        if ist[dec + i] == 1:
            any_decider = True
            pos, vel, body = wpos[i], wvel[i], wbody[i]
            a = actions[i]
            if a <= 0 or a >= n:
                hold_ball(i, n, m, pr[L.HOLD_KICK_RATIO], pos, vel, body, ctype, carg1, carg2,
                          ball, pr)
            else:
                sort_by_distance(pos, i, 0, n, i, mates)
                target = mates[a - 1]
                ist[L.PASSER] = i
                ist[L.PASS_TARGET] = target
                pass_ball(i, target, pos, vel, body, ctype, carg1, carg2, ball, pr)
            ist[L.LAST_DEC + i] = ist[L.CYCLE]
    p = ist[L.PASSER]
    if p >= 0 and ctype[p] == CMD_NONE and kickable(wpos[p], p, ball, pr):
        pass_ball(p, ist[L.PASS_TARGET], wpos[p], wvel[p], wbody[p], ctype, carg1, carg2, ball,
                  pr)
        any_decider = True
    shared = pr[L.PERCEPTION] == L.PERCEPTION_FULL  # every view is the truth: decide once
    chaser = -1
    fx = 0.0
    fy = 0.0
    for i in range(n):
        if ctype[i] != CMD_NONE or ist[dec + i] == 1:
            continue
        pos, vel, body = wpos[i], wvel[i], wbody[i]
        if shared and chaser != -1:
            pass
        elif not any_decider:
            chaser = -1
            fx = pos[ball, 0]  # where the next pass will come from
            fy = pos[ball, 1]
            # UT: intercept if this keeper is the teammate that reaches the ball soonest
            best = 1e18
            for k in range(n):
                if k == p:
                    continue
                t, x, y = intercept(k, pos, vel, body, ball, pr)
                if t < best:
                    best = t
                    chaser = k
                    fx = x
                    fy = y
        else:
            fx = pos[ball, 0]
            fy = pos[ball, 1]
        if i == chaser:
            if not go_to_point(i, fx, fy, 0.3, pos, vel, body, ctype, carg1, carg2, pr):
                face_point(i, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
        else:
            get_open(i, n, m, fx, fy, pos, vel, body, ctype, carg1, carg2, pr)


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
def taker_commands(wpos, wvel, wbody, wconf, n, m, pr, ctype, carg1, carg2):
    """Commands of all takers (module docstring), each from its own world model."""
    ball = n + m
    order = np.empty(m, dtype=np.int64)
    n_int = int(pr[L.N_INTERCEPTORS])
    for j in range(n, n + m):
        pos, vel, body = wpos[j], wvel[j], wbody[j]
        sort_by_distance(pos, ball, n, m, -1, order)
        rank = 0
        while order[rank] != j:
            rank += 1
        # the keeper nearest the ball stands in for the UT "fastest keeper" (the one with it)
        near = 0
        best = 1e18
        for i in range(n):
            d = (pos[i, 0] - pos[ball, 0]) ** 2 + (pos[i, 1] - pos[ball, 1]) ** 2
            if d < best:
                best = d
                near = i
        keeper_has = kickable(pos, near, ball, pr)
        first = order[0]
        first_alone = kickable(pos, first, ball, pr) and best > (
            (pos[first, 0] - pos[ball, 0]) ** 2 + (pos[first, 1] - pos[ball, 1]) ** 2)
        if rank == 0 and kickable(pos, j, ball, pr):
            hold_ball(j, 0, n, pr[L.TAKER_HOLD_KICK_RATIO], pos, vel, body, ctype, carg1, carg2,
                      ball, pr)
        elif rank >= n_int and n > 1:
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
            t, x, y = intercept(j, pos, vel, body, ball, pr)
            if not go_to_point(j, x, y, 0.3, pos, vel, body, ctype, carg1, carg2, pr):
                face_point(j, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)
