"""Keepaway referee: reset placement, episode endings (ball out, 4-cycle taker control), deciders.

As the server's KeepawayRef (rcssserver src/referee.cpp, analyse / resetField) when
KeepawayParams.server_referee is on (default). Reset: keeper slots 0, 1, 2 are the bottom-left,
bottom-right and top-right corners (each uniformly 0..3 m inside per axis), slots >= 3 the centre
(+-1 m); keeper i takes slot (r + i) mod n for a random r in 0..n-1; all takers start 0..3 m
inside the top-left corner; the ball starts 4 m in (per axis) from the bottom-left corner.
Every player faces the ball at the start unless KeepawayParams.reset_keeps_body (the server's
Player::place leaves the body angle).
Off: r is drawn over the three corners and keepers beyond the third always start at the centre.
"""

from __future__ import annotations

import math

from numba import njit

from keepaway_sim import layout as L

# corner (sign x, sign y) of the three keeper corners, then the takers' corner
_CORNER_SX = (-1.0, 1.0, 1.0, -1.0)
_CORNER_SY = (-1.0, -1.0, 1.0, 1.0)


@njit(cache=True)
def _corner_point(c, u0, u1, half, spread):
    sx = _CORNER_SX[c]
    sy = _CORNER_SY[c]
    return sx * (half - spread * u0), sy * (half - spread * u1)


@njit(cache=True)
def reset_world(pos, vel, body, ist, noise, off, n, m, pr):
    """Place a new episode using noise[off : off + 1 + 2(n+m)] and clear the episode counters."""
    half = pr[L.HALF_REGION]
    spread = pr[L.RESET_CORNER_SPREAD]
    slots = n if pr[L.SERVER_REFEREE] > 0.0 else 3
    rot = min(int(noise[off] * slots), slots - 1)
    for i in range(n):
        u0 = noise[off + 1 + 2 * i]
        u1 = noise[off + 2 + 2 * i]
        slot = (rot + i) % slots if i < 3 or slots > 3 else 3
        if slot < 3:
            x, y = _corner_point(slot, u0, u1, half, spread)
        else:
            c = pr[L.RESET_CENTRE_SPREAD]
            x, y = c * (2.0 * u0 - 1.0), c * (2.0 * u1 - 1.0)
        pos[i, 0] = x
        pos[i, 1] = y
    for j in range(n, n + m):
        x, y = _corner_point(3, noise[off + 1 + 2 * j], noise[off + 2 + 2 * j], half, spread)
        pos[j, 0] = x
        pos[j, 1] = y
    ball = n + m
    pos[ball, 0] = -half + pr[L.RESET_BALL_INSET]
    pos[ball, 1] = -half + pr[L.RESET_BALL_INSET]
    for j in range(n + m + 1):
        vel[j, 0] = 0.0
        vel[j, 1] = 0.0
    if pr[L.RESET_KEEPS_BODY] == 0.0 or ist[L.EPISODE] < 0:  # Player::place keeps the body
        for j in range(n + m):
            body[j] = math.atan2(pos[ball, 1] - pos[j, 1], pos[ball, 0] - pos[j, 0])
    ist[L.CYCLE] = 0
    ist[L.TAKE_COUNT] = 0
    ist[L.PASSER] = -1
    ist[L.PASS_TARGET] = -1
    ist[L.DONE] = 0
    ist[L.END_REASON] = L.END_NONE
    ist[L.EPISODE] += 1
    for i in range(n):
        ist[L.LAST_DEC + i] = -1
    update_control(pos, ist, n, m, pr)


@njit(cache=True, inline="always")
def kickable(pos, i, ball, pr):
    """True if player i has the ball within its kickable distance."""
    dx = pos[ball, 0] - pos[i, 0]
    dy = pos[ball, 1] - pos[i, 1]
    return dx * dx + dy * dy <= pr[L.KICKABLE_DIST] * pr[L.KICKABLE_DIST]


@njit(cache=True)
def referee_check(pos, ist, n, m, pr):
    """After the motion and collisions: end the episode or update the take counter.

    server_referee (KeepawayRef::analyse): ball out of the region ends it first; else a counter
    that reached take_cycles at an earlier check ends it; else a taker within kickable distance
    (strictly, as the referee tests) adds one, a keeper with no taker resets it, nobody leaves
    it. Off: a taker adds one, anything else resets, and the count ends it in the same check.
    """
    ball = n + m
    half = pr[L.HALF_REGION]
    kd2 = pr[L.KICKABLE_DIST] * pr[L.KICKABLE_DIST]
    out = abs(pos[ball, 0]) >= half or abs(pos[ball, 1]) >= half
    if pr[L.SERVER_REFEREE] > 0.0:
        if out:
            ist[L.DONE] = 1
            ist[L.END_REASON] = L.END_BALL_OUT
            return
        if ist[L.TAKE_COUNT] >= int(pr[L.TAKE_CYCLES]):
            ist[L.DONE] = 1
            ist[L.END_REASON] = L.END_TAKEN
            return
        keeper_has = False
        for i in range(n):
            dx = pos[ball, 0] - pos[i, 0]
            dy = pos[ball, 1] - pos[i, 1]
            if dx * dx + dy * dy < kd2:
                keeper_has = True
                break
        for j in range(n, n + m):
            dx = pos[ball, 0] - pos[j, 0]
            dy = pos[ball, 1] - pos[j, 1]
            if dx * dx + dy * dy < kd2:
                ist[L.TAKE_COUNT] += 1
                return
        if keeper_has:
            ist[L.TAKE_COUNT] = 0
        return
    taker_has = False
    for j in range(n, n + m):
        if kickable(pos, j, ball, pr):
            taker_has = True
            break
    if taker_has:
        ist[L.TAKE_COUNT] += 1
    else:
        ist[L.TAKE_COUNT] = 0
    if out:
        ist[L.DONE] = 1
        ist[L.END_REASON] = L.END_BALL_OUT
    elif ist[L.TAKE_COUNT] >= int(pr[L.TAKE_CYCLES]):
        ist[L.DONE] = 1
        ist[L.END_REASON] = L.END_TAKEN


@njit(cache=True)
def update_control(pos, ist, n, m, pr):
    """End a pass follow-through (ut_follow_through: once the passer cannot kick; else once
    another player can); mark the keepers that decide."""
    ball = n + m
    dec = L.LAST_DEC + n
    p = ist[L.PASSER]
    if p >= 0 and pr[L.UT_FOLLOW_THROUGH] > 0.0:
        # KeepawayPlayer::keeperWithBall: the pass is repeated only in a cycle right after one;
        # a passer that loses the ball for a cycle decides afresh when it gets it back
        if not kickable(pos, p, ball, pr):
            ist[L.PASSER] = -1
            ist[L.PASS_TARGET] = -1
    elif p >= 0:
        for j in range(n + m):
            if j != p and kickable(pos, j, ball, pr):
                ist[L.PASSER] = -1
                ist[L.PASS_TARGET] = -1
                break
    for i in range(n):
        ist[dec + i] = 1 if (ist[L.DONE] == 0 and i != ist[L.PASSER]
                             and kickable(pos, i, ball, pr)) else 0
