"""Keepaway skills built on the low-level commands: go-to-point, intercept, hold, pass, get-open.

Each ``@njit`` skill writes one body command (type, arg1, arg2) for player i into the command
arrays; none moves anything directly. The formulas follow the UT Keepaway players (built on
UvA Trilearn) as summarised in shared/reference/keepaway.md, simplified where noted.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.physics import (CMD_DASH, CMD_KICK, CMD_NONE, CMD_TURN, DEG, clamp, kick_rate,
                                   norm_angle)

INTERCEPT_HORIZON = 60  # cycles looked ahead when predicting where a player meets the ball
MIN_TURN_THRESHOLD = 12.0 * DEG  # body error below which a player dashes instead of turning


@njit(cache=True, inline="always")
def set_turn_to(i, angle, vel, ctype, carg1, carg2, pr):
    """Turn player i by ``angle`` (rad) relative to its body, pre-compensating for inertia."""
    speed = math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2)
    moment = angle / DEG * (1.0 + pr[L.INERTIA_MOMENT] * speed)
    ctype[i] = CMD_TURN
    carg1[i] = clamp(moment, pr[L.MIN_MOMENT], pr[L.MAX_MOMENT])
    carg2[i] = 0.0


@njit(cache=True, inline="always")
def face_point(i, tx, ty, pos, vel, body, ctype, carg1, carg2, pr):
    """Turn player i toward (tx, ty) when its body is more than 10 degrees off; else do nothing."""
    ang = norm_angle(math.atan2(ty - pos[i, 1] - vel[i, 1], tx - pos[i, 0] - vel[i, 0]) - body[i])
    if abs(ang) > 10.0 * DEG:
        set_turn_to(i, ang, vel, ctype, carg1, carg2, pr)


@njit(cache=True)
def go_to_point(i, tx, ty, buffer, pos, vel, body, ctype, carg1, carg2, pr,
                min_turn=MIN_TURN_THRESHOLD):
    """Turn toward (tx, ty) if facing too far off, else dash to arrive; False if within buffer.

    The body may be off by max(min_turn, atan(0.7 / distance)) before a turn is preferred.
    """
    nx = pos[i, 0] + vel[i, 0]
    ny = pos[i, 1] + vel[i, 1]
    dx = tx - nx
    dy = ty - ny
    d = math.sqrt(dx * dx + dy * dy)
    if d < buffer:
        return False
    ang = norm_angle(math.atan2(dy, dx) - body[i])
    threshold = max(min_turn, math.atan2(0.7, d))
    if abs(ang) > threshold:
        set_turn_to(i, ang, vel, ctype, carg1, carg2, pr)
    else:
        ctype[i] = CMD_DASH
        carg1[i] = min(pr[L.MAX_POWER], d / (pr[L.EFFORT] * pr[L.DASH_POWER_RATE]))
        carg2[i] = 0.0
    return True


@njit(cache=True)
def intercept(i, pos, vel, body, n_players, pr):
    """Predicted (cycles, x, y) where player i can first reach the rolling ball.

    Ball positions follow the noise-free server motion; the player is credited with its dash
    steady-state speed plus one turn when it faces more than 12 degrees away.
    """
    ball = n_players
    speed, reach, decay = intercept_params(pr)
    return intercept_s(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], vel[ball, 0],
                       vel[ball, 1], speed, reach, decay)


@njit(cache=True, inline="always")
def intercept_params(pr):
    """(speed, reach, ball decay): the parameters intercept_s reads."""
    speed = min(pr[L.PLAYER_SPEED_MAX], pr[L.EFFORT] * pr[L.MAX_POWER] * pr[L.DASH_POWER_RATE]
                / (1.0 - pr[L.PLAYER_DECAY]))
    return speed, 0.85 * pr[L.KICKABLE_DIST], pr[L.BALL_DECAY]


@njit(cache=True)
def intercept_s(px, py, b, cx, cy, cvx, cvy, speed, reach, decay):
    """intercept for a player at (px, py) with body angle b and the ball at (cx, cy) moving
    (cvx, cvy), intercept_params (speed, reach, decay) given: scalars only, so a loop calling
    it holds no array references (numba counts those atomically)."""
    cos_thr = math.cos(MIN_TURN_THRESHOLD)
    cb = math.cos(b)
    sb = math.sin(b)
    for t in range(INTERCEPT_HORIZON):
        dx = cx - px
        dy = cy - py
        d = math.sqrt(dx * dx + dy * dy)
        rem = d - reach
        if rem <= 0.0:
            return float(t), cx, cy
        steps = rem / speed
        if dx * cb + dy * sb < cos_thr * d:  # facing more than the threshold away
            steps += 1.0
        if steps <= t:
            return float(t), cx, cy
        if cvx * cvx + cvy * cvy < 1e-8:  # the ball has stopped: reached after ceil(steps)
            return float(math.ceil(steps)), cx, cy
        cx += cvx
        cy += cvy
        cvx *= decay
        cvy *= decay
    return float(INTERCEPT_HORIZON), cx, cy


@njit(cache=True)
def kick_with_accel(i, ax, ay, pos, body, ctype, carg1, carg2, n_players, pr):
    """Kick so the ball gains acceleration (ax, ay), shortened to the reachable maximum."""
    ball = n_players
    rate = kick_rate(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], pr)
    if rate <= 0.0:
        return
    a = math.sqrt(ax * ax + ay * ay)
    amax = min(rate * pr[L.MAX_POWER], pr[L.BALL_ACCEL_MAX])
    if a > amax:
        ax *= amax / a
        ay *= amax / a
        a = amax
    ctype[i] = CMD_KICK
    carg1[i] = a / rate
    carg2[i] = norm_angle(math.atan2(ay, ax) - body[i]) / DEG


@njit(cache=True, inline="always")
def max_kick_accel(i, pos, body, n_players, pr):
    """Largest ball acceleration player i can give this cycle (0 if not kickable)."""
    ball = n_players
    rate = kick_rate(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], pr)
    return min(rate * pr[L.MAX_POWER], pr[L.BALL_ACCEL_MAX])


@njit(cache=True)
def hold_ball(i, opp_first, opp_count, ratio, pos, vel, body, ctype, carg1, carg2, n_players,
              pr):
    """HoldBall (Trilearn holdBall): keep the ball at a spot next to the body.

    The opponent (players opp_first..opp_first+opp_count-1) closest to the ball, if within
    hold_taker_dist, sets the spot: hold_angle_deg off the line from it through the holder, on the
    side away from where that opponent is heading; otherwise straight in front of the body. Spot
    distance = player_size + ball_size + ratio * kickable_margin. If the ball already lies within
    hold_still_dist of the spot and stays kickable, the holder does not kick (it faces the region
    centre instead); if the ball is too fast to place in one kick, it is stopped.
    """
    ball = n_players
    best = 1e18
    jbest = -1
    for j in range(opp_first, opp_first + opp_count):
        d = math.sqrt((pos[j, 0] - pos[ball, 0]) ** 2 + (pos[j, 1] - pos[ball, 1]) ** 2)
        if d < best:
            best = d
            jbest = j
    th = body[i]
    if jbest >= 0 and best < pr[L.HOLD_TAKER_DIST]:
        away = math.atan2(pos[i, 1] - pos[jbest, 1], pos[i, 0] - pos[jbest, 0])
        side = -1.0 if norm_angle(body[jbest] - away) >= 0.0 else 1.0
        th = norm_angle(away + side * pr[L.HOLD_ANGLE_DEG] * DEG)
    r = pr[L.PLAYER_SIZE] + pr[L.BALL_SIZE] + ratio * pr[L.KICKABLE_MARGIN]
    cth = math.cos(th)
    sth = math.sin(th)
    gap = math.sqrt((pos[ball, 0] - pos[i, 0] - r * cth) ** 2
                    + (pos[ball, 1] - pos[i, 1] - r * sth) ** 2)
    if gap < pr[L.HOLD_STILL_DIST]:
        nx = pos[ball, 0] + vel[ball, 0] - pos[i, 0] - vel[i, 0]
        ny = pos[ball, 1] + vel[ball, 1] - pos[i, 1] - vel[i, 1]
        if math.sqrt(nx * nx + ny * ny) < 0.85 * pr[L.KICKABLE_DIST]:
            face_point(i, 0.0, 0.0, pos, vel, body, ctype, carg1, carg2, pr)
            return
    tx = pos[i, 0] + vel[i, 0] + r * cth
    ty = pos[i, 1] + vel[i, 1] + r * sth
    ax = tx - pos[ball, 0] - vel[ball, 0]
    ay = ty - pos[ball, 1] - vel[ball, 1]
    bvx = vel[ball, 0]
    bvy = vel[ball, 1]
    if (ax * ax + ay * ay > max_kick_accel(i, pos, body, n_players, pr) ** 2
            and bvx * bvx + bvy * bvy > 0.01):
        ax = -bvx  # cannot place it: freeze the ball
        ay = -bvy
    kick_with_accel(i, ax, ay, pos, body, ctype, carg1, carg2, n_players, pr)


@njit(cache=True)
def pass_ball(i, target, pos, vel, body, ctype, carg1, carg2, n_players, pr):
    """PassBall: kick toward the target player so the ball arrives at about pass_end_speed.

    Initial speed v0 = v_end + d * (1 - ball_decay) (the rolling distance of a decaying ball),
    capped at ball_speed_max. If one kick cannot produce it, kick as hard as possible while keeping
    the resulting velocity on the line to the target.
    """
    ball = n_players
    dx = pos[target, 0] + vel[target, 0] - pos[ball, 0]
    dy = pos[target, 1] + vel[target, 1] - pos[ball, 1]
    d = math.sqrt(dx * dx + dy * dy)
    if d < 1e-9:
        dx, dy, d = 1.0, 0.0, 1.0
    ux = dx / d
    uy = dy / d
    v0 = min(pr[L.BALL_SPEED_MAX], pr[L.PASS_END_SPEED] + d * (1.0 - pr[L.BALL_DECAY]))
    bvx = vel[ball, 0]
    bvy = vel[ball, 1]
    ax = v0 * ux - bvx
    ay = v0 * uy - bvy
    amax = max_kick_accel(i, pos, body, n_players, pr)
    if ax * ax + ay * ay > amax * amax:
        # largest s with |s*u - bv| = amax: s = u.bv + sqrt((u.bv)^2 - |bv|^2 + amax^2)
        ub = ux * bvx + uy * bvy
        disc = ub * ub - (bvx * bvx + bvy * bvy) + amax * amax
        if disc >= 0.0:
            s = min(v0, ub + math.sqrt(disc))
            ax = s * ux - bvx
            ay = s * uy - bvy
    kick_with_accel(i, ax, ay, pos, body, ctype, carg1, carg2, n_players, pr)


@njit(cache=True)
def get_open(i, n, m, bx, by, pos, vel, body, ctype, carg1, carg2, pr):
    """GetOpen: go to the least congested grid point whose pass lane from (bx, by) is free.

    (bx, by) is where the pass will come from: the ball, or where the fastest keeper will reach
    it (UT keeperSupport).
    Grid: getopen_grid^2 points inside the region with a getopen_border inset; congestion = sum
    of 1/distance to the other players; a taker blocks the lane if it lies between (bx, by) and
    the point within getopen_lane * (distance along the lane). No free point: the region centre.
    Within getopen_stay of the target the keeper stays and faces the ball.
    """
    ball = n + m
    half = pr[L.HALF_REGION]
    inner = half - pr[L.GETOPEN_BORDER] * 2.0 * half
    g = int(pr[L.GETOPEN_GRID])
    step = 2.0 * inner / (g - 1) if g > 1 else 0.0
    best = 1e18
    tx = 0.0
    ty = 0.0
    for gx in range(g):
        x = -inner + gx * step if g > 1 else 0.0
        for gy in range(g):
            y = -inner + gy * step if g > 1 else 0.0
            lx = x - bx
            ly = y - by
            ln = math.sqrt(lx * lx + ly * ly)
            safe = True
            if ln > 1e-9:
                for j in range(n, n + m):
                    qx = pos[j, 0] - bx
                    qy = pos[j, 1] - by
                    s = (qx * lx + qy * ly) / ln
                    if s > 0.0 and s < ln:
                        perp = abs(qx * ly - qy * lx) / ln
                        if perp < pr[L.GETOPEN_LANE] * s:
                            safe = False
                            break
            if not safe:
                continue
            cong = 0.0
            for q in range(n + m):
                if q != i:
                    dq = math.sqrt((pos[q, 0] - x) ** 2 + (pos[q, 1] - y) ** 2)
                    cong += 1.0 / max(dq, 0.1)
            if cong < best:
                best = cong
                tx = x
                ty = y
    dx = tx - pos[i, 0]
    dy = ty - pos[i, 1]
    if math.sqrt(dx * dx + dy * dy) < pr[L.GETOPEN_STAY] or not go_to_point(
            i, tx, ty, 0.5, pos, vel, body, ctype, carg1, carg2, pr):
        face_point(i, pos[ball, 0], pos[ball, 1], pos, vel, body, ctype, carg1, carg2, pr)


# ---------------------------------------------------------------------------------------------
# Skills as the UT Keepaway players do them. Sources (tjpalmer/keepaway, player/):
# BasicPlayer.cc (kickTo, accelerateBallToVelocity, kickBallCloseToBody, freezeBall, holdBall,
# turnBodyToPoint, dashToPoint, moveToPos, directTowards, intercept, markMostOpenOpponent, mark,
# getOpenForPassFromInRectangle), WorldModelPredict.cc (predictStateAfterDash/Turn,
# predictCommandTurnTowards, predictCommandToMoveToPos, predictNrCyclesToPoint,
# predictNrCyclesForDistance, predictNrCyclesToObject, predictCommandToInterceptBall),
# WorldModelHighLevel.cc (createInterceptFeatures, getNrInSetInCone), WorldModel.cc
# (getPowerForDash, getAngleForTurn, getKickSpeedToTravel, getMarkingPosition), PlayerSettings.cc
# (KeepawayParams.when_to_*). UvA plays every team left to right: the takers (right side) see
# the field rotated by 180 degrees, so their "angle 0" and "opponent goal" are mirrored (side).
# Constants written inline in those functions are named here.
# ---------------------------------------------------------------------------------------------

KEEPER_SIDE = 1.0
TAKER_SIDE = -1.0
PITCH_HALF_LENGTH = 52.5     # UvA SoccerTypes.h PITCH_LENGTH / 2 (opponent goal x)
PITCH_HALF_WIDTH = 34.0      # PITCH_WIDTH / 2
KICK_CLOSE_RATIO = 0.16      # kickBallCloseToBody's default dKickRatio (BasicPlayer.h)
KICK_TO_POWER_SLACK = 1.05   # kickTo: shoot if the power needed is <= 1.05 max (or 1.30 ...)
KICK_TO_POWER_OPP = 1.30     # ... when an opponent is within KICK_TO_OPP_DIST of the ball
KICK_TO_OPP_DIST = 2.0
HOLD_STAY_KICKABLE = 0.85    # holdBall: the turn keeps the ball within 0.85 kickable distance
FREEZE_KEEP = 0.8            # freezeBall: the stopped ball stays within 0.8 kickable distance
FREEZE_PULL = 0.7            # ... else pull it to 0.7 kickable distance
MOVE_DIST_BACK = 2.5         # predictCommandToMoveToPos default dDistBack (m)
TURN_BACK_CHECK = 0.9        # predictCommandTurnTowards: "intercept with back" line distance
CYCLES_TURN_ANGLE = 20.0 * DEG  # predictNrCyclesToPoint: count turn-like backward dashes
INTERCEPT_STAY = 0.5         # predictCommandToInterceptBall: already there, do not move (m)
INTERCEPT_EXTRA = 20         # ... look this many cycles past the first reachable point
MARK_CONE = 0.3              # markMostOpenOpponent / leastCongestedPoint cone width
MARK_SHIFT = 1.0             # BasicPlayer::getMarkingPosition: 1 m toward the own goal line
MARK_TURN_DIST = 2.0         # mark(): within this of the mark, turn 80 degrees off the keeper
MARK_TURN_ANGLE = 80.0 * DEG
MARK_MOVE_TURN = 25.0 * DEG  # mark(): moveToPos(posMark, 25, 3.0)
MARK_MOVE_BACK = 3.0
GETOPEN_BUFFER = 1.5         # getOpenForPassFromInRectangle: stay within 1.5 m of the point
MAX_TEAMMATES = 11
EPS = 0.0001                 # UvA EPSILON


@njit(cache=True, inline="always")
def move_params(pr):
    """The server parameters the move predictions read, as a tuple: passed by value, so the
    prediction loops hold no reference to the ``pr`` array (numba counts those atomically)."""
    return (pr[L.DASH_POWER_RATE], pr[L.EFFORT], pr[L.PLAYER_SPEED_MAX], pr[L.PLAYER_DECAY],
            pr[L.INERTIA_MOMENT], pr[L.MIN_MOMENT], pr[L.MAX_MOMENT], pr[L.KICKABLE_DIST],
            pr[L.MIN_POWER], pr[L.MAX_POWER])


# indices into move_params
M_DASH_RATE, M_EFFORT, M_SPEED_MAX, M_DECAY, M_INERTIA, M_MIN_MOMENT, M_MAX_MOMENT, M_KICK, \
    M_MIN_POWER, M_MAX_POWER = range(10)


@njit(cache=True, inline="always")
def ut_dash_state(power, px, py, vx, vy, direction, pr):
    """predictStateAfterDash: (x, y, vx, vy) after a noise-free dash of ``power``."""
    return _dash_cs(power, px, py, vx, vy, math.cos(direction), math.sin(direction),
                    move_params(pr))


# The *_cs variants take (and pass on) the cosine and sine of the body angle, so the prediction
# loops compute them once per body angle instead of in every step (the same values).
@njit(cache=True, inline="always")
def _dash_cs(power, px, py, vx, vy, c, s_, mp):
    """ut_dash_state with the direction's cos c and sin s_ and move_params mp given."""
    a = power * mp[M_DASH_RATE] * mp[M_EFFORT]
    vx += a * c
    vy += a * s_
    s = math.sqrt(vx * vx + vy * vy)
    if s > mp[M_SPEED_MAX]:
        vx *= mp[M_SPEED_MAX] / s
        vy *= mp[M_SPEED_MAX] / s
    px += vx
    py += vy
    return px, py, vx * mp[M_DECAY], vy * mp[M_DECAY]


@njit(cache=True, inline="always")
def ut_angle_for_turn(ang, speed, pr):
    """getAngleForTurn: turn moment (degrees) that turns the body by ``ang`` (rad)."""
    return _angle_for_turn(ang, speed, move_params(pr))


@njit(cache=True, inline="always")
def _angle_for_turn(ang, speed, mp):
    """ut_angle_for_turn with move_params mp."""
    return clamp(ang / DEG * (1.0 + mp[M_INERTIA] * speed), mp[M_MIN_MOMENT], mp[M_MAX_MOMENT])


@njit(cache=True, inline="always")
def ut_turn_state(moment, px, py, vx, vy, b, pr):
    """predictStateAfterTurn: (x, y, vx, vy, body) after turn(moment) (then rolling)."""
    px, py, vx, vy, b, _, _ = _turn_cs(moment, px, py, vx, vy, b, move_params(pr))
    return px, py, vx, vy, b


@njit(cache=True, inline="always")
def _turn_cs(moment, px, py, vx, vy, b, mp):
    """ut_turn_state (move_params mp), also returning the new body angle's cos and sin."""
    b = norm_angle(b + moment * DEG / (1.0 + mp[M_INERTIA] * math.sqrt(vx * vx + vy * vy)))
    c = math.cos(b)
    s_ = math.sin(b)
    px, py, vx, vy = _dash_cs(0.0, px, py, vx, vy, c, s_, mp)
    return px, py, vx, vy, b, c, s_


@njit(cache=True, inline="always")
def ut_apply(ct, arg, px, py, vx, vy, b, pr):
    """predictStateAfterCommand for a dash or turn (anything else: rolling)."""
    px, py, vx, vy, b, _, _ = _apply_cs(ct, arg, px, py, vx, vy, b, math.cos(b), math.sin(b),
                                        move_params(pr))
    return px, py, vx, vy, b


@njit(cache=True, inline="always")
def _apply_cs(ct, arg, px, py, vx, vy, b, c, s_, mp):
    """ut_apply with the body's cos c and sin s_ and move_params mp; returns the new state
    and its cos, sin."""
    if ct == CMD_TURN:
        return _turn_cs(arg, px, py, vx, vy, b, mp)
    power = arg if ct == CMD_DASH else 0.0
    px, py, vx, vy = _dash_cs(power, px, py, vx, vy, c, s_, mp)
    return px, py, vx, vy, b, c, s_


@njit(cache=True, inline="always")
def ut_power_for_dash(rx, ry, b, vx, vy, cycles, pr):
    """getPowerForDash: power to cover the body-axis part of (rx, ry) in ``cycles`` cycles.

    Negative when the point lies behind or the player would overshoot (UT dashes backwards).
    """
    return _power_cs(rx, ry, math.cos(b), math.sin(b), vx, vy, cycles, move_params(pr))


@njit(cache=True, inline="always")
def _power_cs(rx, ry, c, s, vx, vy, cycles, mp):
    """ut_power_for_dash with the body's cos c and sin s and move_params mp given."""
    d = rx * c + ry * s
    if cycles <= 0:
        cycles = 1
    r = mp[M_DECAY]
    acc = d * (1.0 - r) / (1.0 - r ** cycles)
    if acc > mp[M_SPEED_MAX]:
        acc = mp[M_SPEED_MAX]
    acc -= vx * c + vy * s
    return clamp(acc / (mp[M_DASH_RATE] * mp[M_EFFORT]), mp[M_MIN_POWER], mp[M_MAX_POWER])


@njit(cache=True, inline="always")
def ut_turn_towards(tx, ty, cycles, dist_back, px, py, vx, vy, b, pr):
    """predictCommandTurnTowards: (True, moment) of the first turn toward (tx, ty), or (False, 0).

    Turns while the point lies more than 0.9/2/3 kickable distances (by distance) off the body
    line through the rolled-out position, or lies behind farther than dist_back; at most 5.
    """
    return _turn_towards_cs(tx, ty, cycles, dist_back, px, py, vx, vy, b, math.cos(b),
                            math.sin(b), move_params(pr))


@njit(cache=True, inline="always")
def _turn_towards_cs(tx, ty, cycles, dist_back, px, py, vx, vy, b, cb, sb_, mp):
    """ut_turn_towards with the body's cos cb and sin sb_ and move_params mp given."""
    qx = px
    qy = py
    qvx = vx
    qvy = vy
    for _ in range(min(cycles, 4)):
        qx, qy, qvx, qvy = _dash_cs(0.0, qx, qy, qvx, qvy, cb, sb_, mp)
    kick = mp[M_KICK]
    d_now = math.sqrt((tx - px) ** 2 + (ty - py) ** 2)
    # (the UT code's first "> 30 -> 4.0" case is overwritten by the "> 20" case)
    ratio = 3.0 if d_now > 20.0 else (2.0 if d_now > 10.0 else 0.90)
    dx = tx - qx
    dy = ty - qy
    d_pred = math.sqrt(dx * dx + dy * dy)
    ang_dir = math.atan2(dy, dx)
    line = abs(dx * sb_ - dy * cb)
    ang_to = norm_angle(ang_dir - b)
    ang_to0 = ang_to  # UT's angTmp is 180 unless angTo is exactly 0 (operator precedence)
    sx = px
    sy = py
    svx = vx
    svy = vy
    sb = b
    turn = 0
    first = 0.0
    while ((line > ratio * kick or (d_pred > dist_back and abs(ang_to) > 0.5 * math.pi))
           and turn < 5 and ang_to0 != 0.0):
        moment = _angle_for_turn(norm_angle(ang_dir - sb), math.sqrt(svx * svx + svy * svy),
                                 mp)
        if turn == 0:
            first = moment
        sx, sy, svx, svy, sb, c, s_ = _turn_cs(moment, sx, sy, svx, svy, sb, mp)
        line = abs(dx * s_ - dy * c)
        ang_to = norm_angle(ang_dir - sb)
        turn += 1
    if turn > 1 and cycles < 4 and d_pred < dist_back:
        moment = _angle_for_turn(norm_angle(ang_dir + math.pi - b),
                                 math.sqrt(vx * vx + vy * vy), mp)
        sx, sy, svx, svy, sb, c, s_ = _turn_cs(moment, px, py, vx, vy, b, mp)
        if abs(dx * s_ - dy * c) < TURN_BACK_CHECK * kick:
            return True, moment  # turn around and intercept with the back
    return turn > 0, first


@njit(cache=True, inline="always")
def ut_move_command(tx, ty, cycles, dist_back, px, py, vx, vy, b, pr):
    """predictCommandToMoveToPos: (CMD_TURN, moment) or (CMD_DASH, power) toward (tx, ty)."""
    return _move_cs(tx, ty, cycles, dist_back, px, py, vx, vy, b, math.cos(b), math.sin(b),
                    move_params(pr))


@njit(cache=True, inline="always")
def _move_cs(tx, ty, cycles, dist_back, px, py, vx, vy, b, cb, sb, mp):
    """ut_move_command with the body's cos cb and sin sb and move_params mp given."""
    turn, moment = _turn_towards_cs(tx, ty, cycles, dist_back, px, py, vx, vy, b, cb, sb, mp)
    if turn:
        return CMD_TURN, moment
    return CMD_DASH, _power_cs(tx - px, ty - py, cb, sb, vx, vy, cycles, mp)


@njit(cache=True, inline="always")
def ut_cycles_for_distance(dist, speed, pr):
    """predictNrCyclesForDistance: full-power dashes (from ``speed``) to come within kickable."""
    return _cycles_for_distance(dist, speed, move_params(pr))


@njit(cache=True, inline="always")
def _cycles_for_distance(dist, speed, mp):
    """ut_cycles_for_distance with move_params mp."""
    prev = -1.0
    c = 0
    kick = mp[M_KICK]
    while dist > kick and (abs(speed - prev) > EPS or speed < 0.3) and c < 40:
        prev = speed
        speed = min(speed + mp[M_MAX_POWER] * mp[M_DASH_RATE], mp[M_SPEED_MAX])
        dist = max(0.0, dist - speed)
        speed *= mp[M_DECAY]
        c += 1
    speed /= mp[M_DECAY]
    if dist > kick:
        c += int(math.ceil((dist - kick) / speed))
    return max(0, c)


@njit(cache=True, inline="always")
def ut_cycles_to_point(k, tx, ty, own, pos, vel, body, pr):
    """predictNrCyclesToPoint: cycles player k needs to come within kickable of (tx, ty).

    Turns (and turn-like backward dashes) are simulated; then the agent itself (own) simulates
    every move, another player is credited full-power dashes (ut_cycles_for_distance).
    """
    return _cycles_to_point_cap(k, tx, ty, own, pos, vel, body, pr, NO_CAP)


NO_CAP = 1 << 30


@njit(cache=True, inline="always")
def _cycles_to_point_cap(k, tx, ty, own, pos, vel, body, pr, cap):
    """ut_cycles_to_point, except that a count that reaches ``cap`` is returned at once (the
    answer is then some value >= cap, not the exact one)."""
    return _cycles_to_point_s(tx, ty, own, pos[k, 0], pos[k, 1], vel[k, 0], vel[k, 1], body[k],
                              move_params(pr), cap)


@njit(cache=True)
def _cycles_to_point_s(tx, ty, own, px, py, vx, vy, b, mp, cap):
    """_cycles_to_point_cap for a player at (px, py) moving (vx, vy) with body angle b,
    move_params mp: scalars only (the prediction loops call it without array references)."""
    kick = mp[M_KICK]
    if math.sqrt((tx - px) ** 2 + (ty - py) ** 2) < kick:
        return 0
    ang_des = math.atan2(ty - py, tx - px)
    cb = math.cos(b)
    sb = math.sin(b)
    c = 0
    ct, arg = _move_cs(tx, ty, 1, MOVE_DIST_BACK, px, py, vx, vy, b, cb, sb, mp)
    while (ct == CMD_TURN or (abs(norm_angle(b - ang_des)) > CYCLES_TURN_ANGLE
                              and ct == CMD_DASH and arg < 0.0)) and c < 50:
        c += 1
        px, py, vx, vy, b, cb, sb = _apply_cs(ct, arg, px, py, vx, vy, b, cb, sb, mp)
        if math.sqrt((tx - px) ** 2 + (ty - py) ** 2) < kick:
            return c
        if c >= cap:
            return c
        ct, arg = _move_cs(tx, ty, 1, MOVE_DIST_BACK, px, py, vx, vy, b, cb, sb, mp)
    if not own:
        dv = vx * cb + vy * sb
        return c + _cycles_for_distance(math.sqrt((px - tx) ** 2 + (py - ty) ** 2), dv, mp)
    guard = 0
    while math.sqrt((tx - px) ** 2 + (ty - py) ** 2) > kick and guard < 100:
        if c >= cap:
            return c
        ct, arg = _move_cs(tx, ty, 1, MOVE_DIST_BACK, px, py, vx, vy, b, cb, sb, mp)
        px, py, vx, vy, b, cb, sb = _apply_cs(ct, arg, px, py, vx, vy, b, cb, sb, mp)
        c += 1
        guard += 1
    return c


@njit(cache=True, inline="always")
def ut_ball_after(t, pos, vel, ball, pr):
    """predictPosAfterNrCycles(OBJECT_BALL, t): noise-free rolling ball position."""
    x, y, vx, vy, d = ball_roll_state(pos, vel, ball, pr)
    return _ball_at(t, x, y, vx, vy, d)


@njit(cache=True, inline="always")
def ball_roll_state(pos, vel, ball, pr):
    """(x, y, vx, vy, decay) of the ball, the arguments of _ball_at after t."""
    return pos[ball, 0], pos[ball, 1], vel[ball, 0], vel[ball, 1], pr[L.BALL_DECAY]


@njit(cache=True, inline="always")
def _ball_at(t, x, y, vx, vy, d):
    """ut_ball_after from the ball's position, velocity and decay d (scalars: prediction loops
    call it without holding the arrays)."""
    f = (1.0 - d ** t) / (1.0 - d)
    return x + vx * f, y + vy * f


@njit(cache=True, inline="always")
def ut_in_field(x, y):
    """WorldModel::isInField: inside the 105 m x 68 m pitch."""
    return abs(x) < PITCH_HALF_LENGTH and abs(y) < PITCH_HALF_WIDTH


@njit(cache=True)
def ut_fastest_to_ball(first, count, own, pos, vel, body, ball, pr):
    """(player, cycles): who of first..first+count-1 reaches the ball first (createInterceptFeatures).

    For each future ball position t = 0, 1, .. (when_to_intercept), every player whose straight
    distance allows it is predicted (ut_cycles_to_point; ``own`` is the viewer, which simulates
    itself); the first t that someone reaches wins, ties to the lower index. (-1, 100) if nobody.
    Simplification: UT stops looking for teammates once an opponent has been found faster.

    Only who reaches it within t cycles matters at t, so predictions stop at t + 1 cycles (or at
    the best so far); if nobody ever reaches it, the last t with candidates is predicted again
    in full for the answer's player.
    """
    smax = pr[L.PLAYER_SPEED_MAX]
    mp = move_params(pr)
    best_k = -1
    best_t = -1
    best_cut = False
    b0x, b0y, b0vx, b0vy, bd = ball_roll_state(pos, vel, ball, pr)
    for t in range(int(pr[L.WHEN_TO_INTERCEPT]) + 1):
        x, y = _ball_at(t, b0x, b0y, b0vx, b0vy, bd)
        mint = 100
        kt = -1
        cut = False
        for k in range(first, first + count):
            if math.sqrt((pos[k, 0] - x) ** 2 + (pos[k, 1] - y) ** 2) / smax < t + 1:
                cap = min(mint, t + 1)
                c = _cycles_to_point_s(x, y, k == own, pos[k, 0], pos[k, 1], vel[k, 0],
                                       vel[k, 1], body[k], mp, cap)
                if c >= cap and cap < mint:
                    cut = True  # c is a stand-in >= t + 1: kt may not be the exact argmin
                if c < mint:
                    mint = c
                    kt = k
        if kt >= 0:
            best_k = kt
            best_t = t
            best_cut = cut
        if mint <= t:
            return kt, t  # exact: a count <= t is never cut
    if best_cut:
        x, y = ut_ball_after(best_t, pos, vel, ball, pr)
        mint = 100
        for k in range(first, first + count):
            if math.sqrt((pos[k, 0] - x) ** 2 + (pos[k, 1] - y) ** 2) / smax < best_t + 1:
                c = _cycles_to_point_s(x, y, k == own, pos[k, 0], pos[k, 1], vel[k, 0],
                                       vel[k, 1], body[k], mp, mint)
                if c < mint:
                    mint = c
                    best_k = k
    return best_k, 100


@njit(cache=True)
def ut_fastest_keeper_with_takers(n, m, own, pos, vel, body, ball, pr):
    """(keeper, cycles): createInterceptFeatures' fastest teammate to the ball in keeper
    ``own``'s view, the takers counted (KeepawayParams.ut_fastest_with_takers).

    For t = 0, 1, .. a keeper that reaches the ball's position at t within t cycles answers as
    in ut_fastest_to_ball (the teammates are checked before the opponents at the same t). If a
    taker does so first, at some t below when_to_intercept (at that last t the teammates
    answer regardless: bLastCall), the answer is the keeper that reaches that ball position in
    the fewest cycles (getFastestInSetTo(OBJECT_SET_TEAMMATES, posObj, 0, 0): the keepers in
    index order, each skipped whose straight distance / player_speed_max is not below the best
    count so far), with that count.
    """
    k, tk = ut_fastest_to_ball(0, n, own, pos, vel, body, ball, pr)
    smax = pr[L.PLAYER_SPEED_MAX]
    mp = move_params(pr)
    b0x, b0y, b0vx, b0vy, bd = ball_roll_state(pos, vel, ball, pr)
    for t in range(min(tk, int(pr[L.WHEN_TO_INTERCEPT]))):
        x, y = _ball_at(t, b0x, b0y, b0vx, b0vy, bd)
        taken = False
        for j in range(n, n + m):
            if math.sqrt((pos[j, 0] - x) ** 2 + (pos[j, 1] - y) ** 2) / smax < t + 1:
                if _cycles_to_point_s(x, y, False, pos[j, 0], pos[j, 1], vel[j, 0], vel[j, 1],
                                      body[j], mp, t + 1) <= t:
                    taken = True
                    break
        if not taken:
            continue
        best = 100
        kbest = -1
        for q in range(n):
            if math.sqrt((pos[q, 0] - x) ** 2 + (pos[q, 1] - y) ** 2) / smax < best:
                c = _cycles_to_point_s(x, y, q == own, pos[q, 0], pos[q, 1], vel[q, 0],
                                       vel[q, 1], body[q], mp, NO_CAP)
                if c < best:
                    best = c
                    kbest = q
        return kbest, best
    return k, tk


@njit(cache=True)
def ut_cycles_to_ball(k, pos, vel, body, ball, pr):
    """predictNrCyclesToObject(k, ball) for a player other than the viewer (101: too far)."""
    bx = pos[ball, 0]
    by = pos[ball, 1]
    if math.sqrt((pos[k, 0] - bx) ** 2 + (pos[k, 1] - by) ** 2) > 40.0:
        return 101
    if math.sqrt(vel[ball, 0] ** 2 + vel[ball, 1] ** 2) < 0.01:
        return ut_cycles_to_point(k, bx, by, False, pos, vel, body, pr)
    c = 0
    to_obj = 100
    x = 0.0
    y = 0.0
    xp = -1000.0  # UvA UnknownDoubleValue
    yp = -1000.0
    limit = int(pr[L.WHEN_TO_INTERCEPT])
    bvx, bvy, bd = vel[ball, 0], vel[ball, 1], pr[L.BALL_DECAY]
    smax = pr[L.PLAYER_SPEED_MAX]
    mp = move_params(pr)
    kx, ky, kvx, kvy, kb = pos[k, 0], pos[k, 1], vel[k, 0], vel[k, 1], body[k]
    while c <= to_obj and c < limit and math.sqrt((x - xp) ** 2 + (y - yp) ** 2) > EPS:
        c += 1
        xp = x
        yp = y
        x, y = _ball_at(c, bx, by, bvx, bvy, bd)
        if math.sqrt((kx - x) ** 2 + (ky - y) ** 2) / smax < c + 1:
            to_obj = _cycles_to_point_s(x, y, False, kx, ky, kvx, kvy, kb, mp, NO_CAP)
    return to_obj


@njit(cache=True)
def ut_turn_body_to_point(i, tx, ty, cycles, pos, vel, body, ctype, carg1, carg2, pr):
    """turnBodyToPoint: turn toward (tx, ty) as seen from the position ``cycles`` ahead."""
    px = pos[i, 0]
    py = pos[i, 1]
    vx = vel[i, 0]
    vy = vel[i, 1]
    for _ in range(cycles):
        px, py, vx, vy = ut_dash_state(0.0, px, py, vx, vy, body[i], pr)
    ang = norm_angle(math.atan2(ty - py, tx - px) - body[i])
    ctype[i] = CMD_TURN
    carg1[i] = ut_angle_for_turn(ang, math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2), pr)
    carg2[i] = 0.0


@njit(cache=True, inline="always")
def ut_dash_to_point(i, tx, ty, cycles, pos, vel, body, ctype, carg1, carg2, pr):
    """dashToPoint: dash with getPowerForDash toward (tx, ty) (negative: backwards / brake)."""
    ctype[i] = CMD_DASH
    carg1[i] = ut_power_for_dash(tx - pos[i, 0], ty - pos[i, 1], body[i], vel[i, 0], vel[i, 1],
                                 cycles, pr)
    carg2[i] = 0.0


@njit(cache=True)
def ut_move_to_pos(i, tx, ty, when_turn, dist_back, pos, vel, body, ctype, carg1, carg2, pr):
    """moveToPos (bMoveBack false): dash if the target lies within ``when_turn`` of the body
    (or of its back, closer than dist_back) seen from the rolled-out position, else
    directTowards: up to 5 simulated turns; 1-2 needed -> turn now, more -> stop first."""
    px = pos[i, 0]
    py = pos[i, 1]
    vx = vel[i, 0]
    vy = vel[i, 1]
    b = body[i]
    k = 1.0 / (1.0 - pr[L.PLAYER_DECAY])  # predictFinalAgentPos
    fx = px + vx * k
    fy = py + vy * k
    ang_dir = math.atan2(ty - fy, tx - fx)
    ang = norm_angle(ang_dir - b)
    back = norm_angle(ang + math.pi)
    d = math.sqrt((tx - px) ** 2 + (ty - py) ** 2)
    if abs(ang) < when_turn or (abs(back) < when_turn and d < dist_back):
        ut_dash_to_point(i, tx, ty, 1, pos, vel, body, ctype, carg1, carg2, pr)
        return
    turns = 0
    while abs(ang) > when_turn and turns < 5:
        turns += 1
        moment = ut_angle_for_turn(ang, math.sqrt(vx * vx + vy * vy), pr)
        px, py, vx, vy, b = ut_turn_state(moment, px, py, vx, vy, b, pr)
        ang = norm_angle(ang_dir - b)
    if turns == 0:
        return  # UT: CMD_ILLEGAL (nothing sent)
    if turns <= 2:
        ut_turn_body_to_point(i, tx, ty, 2, pos, vel, body, ctype, carg1, carg2, pr)
    else:
        ut_dash_to_point(i, pos[i, 0], pos[i, 1], 1, pos, vel, body, ctype, carg1, carg2, pr)


CMD_ILLEGAL = -1              # UvA CMD_ILLEGAL: "no command" from a skill that cannot act
CLOSE_BUFFER_RATIO = 1.0 / 6.0  # interceptClose: circle radius player + ball + margin / 6
CLOSE_DASH_REACH = 0.95      # ... a one-dash interception must end within 0.95 kickable
CLOSE_TURN_REACH = 0.8       # ... a turn (or a stop) must keep the ball within 0.8 kickable
CLOSE_TURN_ANGLE = 25.0 * DEG  # ... angThreshold
CLOSE_OPP_DIST = 3.0         # ... an opponent this close to the agent: take the dash at once
CLOSE_STEPS = 3              # predictCommandToInterceptBall uses socClose below 3 cycles


@njit(cache=True, inline="always")
def _turn_moment_to(tx, ty, cycles, px, py, vx, vy, b, pr):
    """The moment turnBodyToPoint(target, cycles) sends (direction seen from the position
    ``cycles`` ahead, compensated for the current speed)."""
    qx = px
    qy = py
    qvx = vx
    qvy = vy
    for _ in range(cycles):
        qx, qy, qvx, qvy = ut_dash_state(0.0, qx, qy, qvx, qvy, b, pr)
    return ut_angle_for_turn(norm_angle(math.atan2(ty - qy, tx - qx) - b),
                             math.sqrt(vx * vx + vy * vy), pr)


@njit(cache=True)
def ut_collide_with_ball(i, side, pos, vel, body, ball, pr):
    """collideWithBall: (CMD_TURN / CMD_DASH, arg) of a command after which the agent overlaps
    the ball's next position (turn to the own frame's angle 0 first, else dashToPoint), else
    (CMD_ILLEGAL, 0)."""
    px = pos[i, 0]
    py = pos[i, 1]
    vx = vel[i, 0]
    vy = vel[i, 1]
    b = body[i]
    bsp = math.sqrt(vel[ball, 0] ** 2 + vel[ball, 1] ** 2)
    if math.sqrt((pos[ball, 0] - px) ** 2 + (pos[ball, 1] - py) ** 2) > (
            bsp + pr[L.PLAYER_SPEED_MAX]):
        return CMD_ILLEGAL, 0.0
    bx, by = ut_ball_after(1, pos, vel, ball, pr)
    sizes = pr[L.BALL_SIZE] + pr[L.PLAYER_SIZE]
    a0 = 0.0 if side > 0.0 else math.pi
    moment = _turn_moment_to(px + math.cos(a0), py + math.sin(a0), 1, px, py, vx, vy, b, pr)
    qx, qy, _, _, _ = ut_turn_state(moment, px, py, vx, vy, b, pr)
    if math.sqrt((qx - bx) ** 2 + (qy - by) ** 2) < sizes:
        return CMD_TURN, moment
    power = ut_power_for_dash(bx - px, by - py, b, vx, vy, 1, pr)
    qx, qy, _, _ = ut_dash_state(power, px, py, vx, vy, b, pr)
    if math.sqrt((qx - bx) ** 2 + (qy - by) ** 2) < sizes:
        return CMD_DASH, power
    return CMD_ILLEGAL, 0.0


@njit(cache=True)
def ut_intercept_close(i, side, opp_first, opp_count, pos, vel, body, ball, pr):
    """interceptClose (BasicPlayer.cc, after CMU'99): (command type, arg) that brings the ball
    within reach in one or two cycles, or (CMD_ILLEGAL, 0).

    One dash: along the body line through the rolled-out position, to where it meets the
    circle of radius player + ball + margin/6 around the ball's next position (the point
    farther along the own frame's x first), or dashToPoint the ball; it must end within 0.95
    kickable. With an opponent within 3 m of the agent that dash is taken at once; else a turn
    to the own frame's angle 0 (dDesBody; the "far up front" case never applies in the region)
    that keeps the ball within 0.8 kickable next cycle (or the cycle after a second turn) and
    ends within 25 degrees of it, else a collision with the ball, else a stopping dash that
    keeps it within 0.8 kickable, else that turn, else the dash. A ball farther than
    3 player_speed_max + (1 + ball_decay) ball_speed_max + kickable: CMD_ILLEGAL (the UT
    fall-backs of that case cannot apply at such a distance).
    """
    kick = pr[L.KICKABLE_DIST]
    px = pos[i, 0]
    py = pos[i, 1]
    vx = vel[i, 0]
    vy = vel[i, 1]
    b = body[i]
    far = (3.0 * pr[L.PLAYER_SPEED_MAX] + (1.0 + pr[L.BALL_DECAY]) * pr[L.BALL_SPEED_MAX]
           + kick)
    if math.sqrt((pos[ball, 0] - px) ** 2 + (pos[ball, 1] - py) ** 2) > far:
        return CMD_ILLEGAL, 0.0
    c_ct, c_arg = ut_collide_with_ball(i, side, pos, vel, body, ball, pr)
    a_des = 0.0 if side > 0.0 else math.pi  # dDesBody = 0 in the agent's own frame
    ang_turn = norm_angle(a_des - b)
    dopp = 1e18
    for j in range(opp_first, opp_first + opp_count):
        dopp = min(dopp, math.sqrt((pos[j, 0] - px) ** 2 + (pos[j, 1] - py) ** 2))
    opp_close = dopp < CLOSE_OPP_DIST
    q1x, q1y, _, _ = ut_dash_state(0.0, px, py, vx, vy, b, pr)
    b1x, b1y = ut_ball_after(1, pos, vel, ball, pr)
    b2x, b2y = ut_ball_after(2, pos, vel, ball, pr)
    # one dash: the body line through the rolled-out position against the ball's circle
    d_ct = CMD_ILLEGAL
    d_arg = 0.0
    cb = math.cos(b)
    sb = math.sin(b)
    r = pr[L.PLAYER_SIZE] + pr[L.BALL_SIZE] + pr[L.KICKABLE_MARGIN] * CLOSE_BUFFER_RATIO
    ox = q1x - b1x
    oy = q1y - b1y
    half_b = cb * ox + sb * oy
    disc = half_b * half_b - (ox * ox + oy * oy - r * r)
    if disc >= 0.0:
        root = math.sqrt(disc)
        t1 = -half_b + root
        t2 = -half_b - root
        s1x = q1x + t1 * cb
        s1y = q1y + t1 * sb
        s2x = q1x + t2 * cb
        s2y = q1y + t2 * sb
        # UvA's abcFormula puts the larger own-frame x first (y on a vertical line); a
        # tangent gives one point and leaves the second at the origin
        if abs(cb) < EPS:
            swap = side * s2y > side * s1y
        else:
            swap = side * s2x > side * s1x
        if swap:
            s1x, s2x = s2x, s1x
            s1y, s2y = s2y, s1y
        if abs(disc) < EPS:
            s2x = 0.0
            s2y = 0.0
        for k in range(2):
            sx = s1x if k == 0 else s2x
            sy = s1y if k == 0 else s2y
            power = ut_power_for_dash(sx - px, sy - py, b, vx, vy, 1, pr)
            qx, qy, _, _ = ut_dash_state(float(int(power)), px, py, vx, vy, b, pr)
            if math.sqrt((qx - b1x) ** 2 + (qy - b1y) ** 2) < CLOSE_DASH_REACH * kick:
                d_ct = CMD_DASH
                d_arg = power
                break
    if d_ct == CMD_ILLEGAL:
        power = ut_power_for_dash(b1x - px, b1y - py, b, vx, vy, 1, pr)
        qx, qy, _, _ = ut_dash_state(power, px, py, vx, vy, b, pr)
        if math.sqrt((qx - b1x) ** 2 + (qy - b1y) ** 2) < CLOSE_DASH_REACH * kick:
            d_ct = CMD_DASH
            d_arg = power
    if opp_close and d_ct != CMD_ILLEGAL:
        return d_ct, d_arg
    # a turn to the desired heading, checked after one and after two turns
    t_ct = CMD_ILLEGAL
    moment = _turn_moment_to(q1x + math.cos(a_des), q1y + math.sin(a_des), 1, px, py, vx, vy, b,
                             pr)
    tx, ty, tvx, tvy, tb = ut_turn_state(moment, px, py, vx, vy, b, pr)
    if math.sqrt((tx - b1x) ** 2 + (ty - b1y) ** 2) < CLOSE_TURN_REACH * kick:
        t_ct = CMD_TURN
        if abs(norm_angle(a_des - tb)) < CLOSE_TURN_ANGLE:
            return CMD_TURN, moment
    m2 = ut_angle_for_turn(norm_angle(a_des - tb), math.sqrt(tvx * tvx + tvy * tvy), pr)
    tx, ty, tvx, tvy, tb = ut_turn_state(m2, tx, ty, tvx, tvy, tb, pr)
    if math.sqrt((tx - b2x) ** 2 + (ty - b2y) ** 2) < CLOSE_TURN_REACH * kick:
        t_ct = CMD_TURN
        if abs(norm_angle(a_des - tb)) < CLOSE_TURN_ANGLE:
            return CMD_TURN, moment
    if c_ct != CMD_ILLEGAL and abs(ang_turn) > CLOSE_TURN_ANGLE:
        return c_ct, c_arg
    if abs(ang_turn) > CLOSE_TURN_ANGLE:
        power = ut_power_for_dash(0.0, 0.0, b, vx, vy, 1, pr)  # dashToPoint(own position): stop
        qx, qy, _, _ = ut_dash_state(power, px, py, vx, vy, b, pr)
        if math.sqrt((qx - b2x) ** 2 + (qy - b2y) ** 2) < CLOSE_TURN_REACH * kick:
            return CMD_DASH, power
    if t_ct != CMD_ILLEGAL:
        return CMD_TURN, moment
    return d_ct, d_arg


TRAVEL_SLACK = 1e-6           # metres added to ut_max_travel against rounding


@njit(cache=True, inline="always")
def ut_travel_rate(pr):
    """w = a / (1 - decay) of ut_max_travel (0 when the decay is not in (0, 1))."""
    d = pr[L.PLAYER_DECAY]
    if not 0.0 < d < 1.0:
        return 0.0
    return max(abs(pr[L.MIN_POWER]), abs(pr[L.MAX_POWER])) * abs(
        pr[L.DASH_POWER_RATE] * pr[L.EFFORT]) / (1.0 - d)


@njit(cache=True, inline="always")
def ut_max_travel(r, speed, dr, w, mp):
    """Upper bound on the distance a player at ``speed`` covers in its next r predicted moves
    (ut_dash_state / ut_turn_state); dr = decay^r (rounding allowed), w = ut_travel_rate(pr),
    mp = move_params(pr). A move adds at most a = max |power| x dash_power_rate x effort to the
    speed, caps it at player_speed_max, moves, decays: the k-th move's length u_k <= min(speed
    max, decay u_(k-1) + a), so with w = a / (1 - decay) the sum is at most
    r w + (speed - decay w)(1 - decay^r) / (1 - decay). Lets a prediction stop at once when its
    target is out of reach (the same answer, sooner)."""
    bound = r * mp[M_SPEED_MAX]
    d = mp[M_DECAY]
    if 0.0 < d < 1.0:
        bound = min(bound, r * w + (speed - d * w) * (1.0 - dr) / (1.0 - d))
    return bound


@njit(cache=True, inline="always")
def _rolled_out(t, x0, y0, x1, y1, x2, y2, x3, y3, x4, y4):
    """The position rolled out t cycles without commands, from the roll-outs 0..4 (the same
    for every t >= 4)."""
    if t == 0:
        return x0, y0
    if t == 1:
        return x1, y1
    if t == 2:
        return x2, y2
    if t == 3:
        return x3, y3
    return x4, y4


@njit(cache=True)
def ut_intercept(i, side, n, pos, vel, body, ctype, carg1, carg2, n_players, pr):
    """intercept(false): interceptClose, then predictCommandToInterceptBall: move to the first
    ball position player i can reach, its moves simulated cycle by cycle
    (predictCommandToMoveToPos); below 3 cycles the interceptClose command, if it has one
    (KeepawayParams.ut_intercept_close). n: the number of keepers (i's opponents: the other
    team). Not modelled: the hysteresis toward the previous cycle's interception point.
    Returns the interception cycles.
    """
    ball = n_players
    kick = pr[L.KICKABLE_DIST]
    smax = pr[L.PLAYER_SPEED_MAX]
    limit = int(pr[L.WHEN_TO_INTERCEPT])
    # i's position rolled out 0..4 cycles without commands (the same for every t >= 4)
    cb0 = math.cos(body[i])
    sb0 = math.sin(body[i])
    mp = move_params(pr)
    rx1, ry1, rvx, rvy = _dash_cs(0.0, pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1], cb0, sb0, mp)
    rx2, ry2, rvx, rvy = _dash_cs(0.0, rx1, ry1, rvx, rvy, cb0, sb0, mp)
    rx3, ry3, rvx, rvy = _dash_cs(0.0, rx2, ry2, rvx, rvy, cb0, sb0, mp)
    rx4, ry4, rvx, rvy = _dash_cs(0.0, rx3, ry3, rvx, rvy, cb0, sb0, mp)
    d = pr[L.PLAYER_DECAY]
    w = ut_travel_rate(pr)
    first = 100
    t = 0
    bx = 0.0
    by = 0.0
    b0x, b0y, b0vx, b0vy, bd = ball_roll_state(pos, vel, ball, pr)
    while t <= limit and t <= first + INTERCEPT_EXTRA and ut_in_field(bx, by):
        bx, by = _ball_at(t, b0x, b0y, b0vx, b0vy, bd)
        qx, qy = _rolled_out(t, pos[i, 0], pos[i, 1], rx1, ry1, rx2, ry2, rx3, ry3, rx4, ry4)
        if (math.sqrt((qx - bx) ** 2 + (qy - by) ** 2) / smax > t + kick
                or not ut_in_field(bx, by)):
            t += 1
            continue
        px = pos[i, 0]
        py = pos[i, 1]
        vx = vel[i, 0]
        vy = vel[i, 1]
        b = body[i]
        cb = cb0
        sb = sb0
        dr = d ** t  # decay^(moves left), kept by division (a bound needs no exact powers)
        for s in range(t):
            r = t - s
            if math.sqrt((px - bx) ** 2 + (py - by) ** 2) > kick + TRAVEL_SLACK + ut_max_travel(
                    r, math.sqrt(vx * vx + vy * vy), dr, w, mp):
                break  # cannot come within kickable in the moves left
            if d > 0.0:
                dr /= d
            ct, arg = _move_cs(bx, by, r, MOVE_DIST_BACK, px, py, vx, vy, b, cb, sb, mp)
            px, py, vx, vy, b, cb, sb = _apply_cs(ct, arg, px, py, vx, vy, b, cb, sb, mp)
        if math.sqrt((px - bx) ** 2 + (py - by) ** 2) < kick:
            first = t
            break  # without the old-point hysteresis the first reachable point is chosen
        t += 1
    if first < CLOSE_STEPS and pr[L.UT_INTERCEPT_CLOSE] > 0.0:
        if i < n:
            cct, carg = ut_intercept_close(i, side, n, n_players - n, pos, vel, body, ball, pr)
        else:
            cct, carg = ut_intercept_close(i, side, 0, n, pos, vel, body, ball, pr)
        if cct != CMD_ILLEGAL:
            ctype[i] = cct
            carg1[i] = carg
            carg2[i] = 0.0
            return first
    bx, by = ut_ball_after(first, pos, vel, ball, pr)
    qx, qy = _rolled_out(first, pos[i, 0], pos[i, 1], rx1, ry1, rx2, ry2, rx3, ry3, rx4, ry4)
    if math.sqrt((qx - bx) ** 2 + (qy - by) ** 2) < INTERCEPT_STAY:
        # CMD_ILLEGAL -> intercept() turns to the (own frame's) angle 0
        a0 = 0.0 if side > 0.0 else math.pi
        ut_turn_body_to_point(i, pos[i, 0] + math.cos(a0), pos[i, 1] + math.sin(a0), 1, pos, vel,
                              body, ctype, carg1, carg2, pr)
    else:
        ct, arg = ut_move_command(bx, by, first, MOVE_DIST_BACK, pos[i, 0], pos[i, 1], vel[i, 0],
                                  vel[i, 1], body[i], pr)
        ctype[i] = ct
        carg1[i] = arg
        carg2[i] = 0.0
    return first


@njit(cache=True, inline="always")
def ut_kick(i, power, ang, ctype, carg1, carg2):
    """Kick command: power, direction ``ang`` (rad, relative to the body)."""
    ctype[i] = CMD_KICK
    carg1[i] = power
    carg2[i] = norm_angle(ang) / DEG


@njit(cache=True)
def ut_accelerate_ball_to_velocity(i, vdx, vdy, pos, vel, body, ctype, carg1, carg2, n_players,
                                   pr):
    """accelerateBallToVelocity: give the ball velocity (vdx, vdy); if one kick cannot, kick at
    full power so that the ball moves along (vdx, vdy), slower."""
    ball = n_players
    rate = kick_rate(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], pr)
    if rate <= 0.0:
        return
    ax = vdx - vel[ball, 0]
    ay = vdy - vel[ball, 1]
    a = math.sqrt(ax * ax + ay * ay)
    if a < pr[L.BALL_ACCEL_MAX] and a / rate <= pr[L.MAX_POWER]:
        ut_kick(i, a / rate, math.atan2(ay, ax) - body[i], ctype, carg1, carg2)
        return
    s = rate * pr[L.MAX_POWER]
    dv = math.atan2(vdy, vdx)
    tmp = -vel[ball, 0] * math.sin(dv) + vel[ball, 1] * math.cos(dv)  # ball velocity across
    ut_kick(i, pr[L.MAX_POWER], dv - math.asin(clamp(tmp / s, -1.0, 1.0)) - body[i], ctype,
            carg1, carg2)


@njit(cache=True)
def ut_freeze_ball(i, pos, vel, body, ctype, carg1, carg2, n_players, pr):
    """freezeBall: kick against the ball's velocity; if the stopped ball would not stay within
    0.8 kickable distance of the agent's next position, pull it in to 0.7 instead."""
    ball = n_players
    rate = kick_rate(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], pr)
    if rate <= 0.0:
        return
    qx, qy, _, _ = ut_dash_state(0.0, pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1], body[i], pr)
    bvx = vel[ball, 0]
    bvy = vel[ball, 1]
    power = min(math.sqrt(bvx * bvx + bvy * bvy) / rate, pr[L.MAX_POWER])
    ang_deg = norm_angle(math.atan2(bvy, bvx) + math.pi - body[i]) / DEG
    # predictBallInfoAfterCommand truncates power and angle to integers
    g = float(int(ang_deg)) * DEG + body[i]
    nvx = bvx + rate * float(int(power)) * math.cos(g)
    nvy = bvy + rate * float(int(power)) * math.sin(g)
    sp = math.sqrt(nvx * nvx + nvy * nvy)
    if sp > pr[L.BALL_SPEED_MAX]:
        nvx *= pr[L.BALL_SPEED_MAX] / sp
        nvy *= pr[L.BALL_SPEED_MAX] / sp
    nbx = pos[ball, 0] + nvx
    nby = pos[ball, 1] + nvy
    kick = pr[L.KICKABLE_DIST]
    if math.sqrt((nbx - qx) ** 2 + (nby - qy) ** 2) < FREEZE_KEEP * kick:
        ctype[i] = CMD_KICK
        carg1[i] = power
        carg2[i] = ang_deg
        return
    dx = pos[ball, 0] - qx
    dy = pos[ball, 1] - qy
    dq = math.sqrt(dx * dx + dy * dy)
    r = min(FREEZE_PULL * kick, dq - 0.1)
    dirn = math.atan2(dy, dx)
    ut_accelerate_ball_to_velocity(i, qx + r * math.cos(dirn) - pos[ball, 0],
                                   qy + r * math.sin(dirn) - pos[ball, 1], pos, vel, body, ctype,
                                   carg1, carg2, n_players, pr)


@njit(cache=True)
def ut_kick_ball_close_to_body(i, ang, ratio, pos, vel, body, ctype, carg1, carg2, n_players, pr):
    """kickBallCloseToBody: put the ball at ``ang`` (rad, relative to the body), at
    player_size + ball_size + ratio * kickable_margin from the agent's next position; freeze a
    moving ball that one kick cannot place. (The pitch-edge clamp never applies in the region.)
    """
    ball = n_players
    rate = kick_rate(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], pr)
    if rate <= 0.0:
        return
    qx, qy, _, _ = ut_dash_state(0.0, pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1], body[i], pr)
    d = pr[L.PLAYER_SIZE] + pr[L.BALL_SIZE] + pr[L.KICKABLE_MARGIN] * ratio
    g = body[i] + ang
    sx = qx + d * math.cos(g) - pos[ball, 0] - vel[ball, 0]
    sy = qy + d * math.sin(g) - pos[ball, 1] - vel[ball, 1]
    power = math.sqrt(sx * sx + sy * sy) / rate
    if power > pr[L.MAX_POWER]:
        if vel[ball, 0] ** 2 + vel[ball, 1] ** 2 > 0.01:
            ut_freeze_ball(i, pos, vel, body, ctype, carg1, carg2, n_players, pr)
            return
        power = pr[L.MAX_POWER]
    ut_kick(i, power, math.atan2(sy, sx) - body[i], ctype, carg1, carg2)


@njit(cache=True, inline="always")
def ut_kick_speed_to_travel(dist, end_speed, pr):
    """getKickSpeedToTravel: first speed of a ball that covers ``dist`` and then has about
    ``end_speed``: end * (1/decay)^n, n the rounded length of the geometric series."""
    d = pr[L.BALL_DECAY]
    if end_speed < 0.0001:
        return dist * (1.0 - d)
    temp = dist * (1.0 / d - 1.0) / end_speed + 1.0
    n = math.log(temp) / math.log(1.0 / d) if temp > 0.0 else -1.0
    return end_speed * (1.0 / d) ** np.rint(n)


@njit(cache=True)
def ut_kick_to(i, tx, ty, end_speed, opp_first, opp_count, pos, vel, body, ctype, carg1, carg2,
               n_players, pr):
    """kickTo: kick the ball to (tx, ty) to arrive at ``end_speed``.

    Reachable speed: shoot if the power needed is at most 1.05 x max (1.30 x with an opponent
    within 2 m of the ball), else kick the ball close in front of the body (repositioning kick)
    to shoot next cycle. Speed above ball_speed_max: shoot anyway if the ball gains more than
    when_to_kick x ball_accel_max, freeze it if the kick rate is good, else reposition.
    """
    ball = n_players
    rate = kick_rate(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1], pr)
    if rate <= 0.0:
        return
    bx = pos[ball, 0]
    by = pos[ball, 1]
    bvx = vel[ball, 0]
    bvy = vel[ball, 1]
    dirn = math.atan2(ty - by, tx - bx)
    ux = math.cos(dirn)
    uy = math.sin(dirn)
    v0 = ut_kick_speed_to_travel(math.sqrt((tx - bx) ** 2 + (ty - by) ** 2), end_speed, pr)
    qx, qy, _, _ = ut_dash_state(0.0, pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1], body[i], pr)
    sizes = pr[L.BALL_SIZE] + pr[L.PLAYER_SIZE]
    if math.sqrt((qx - bx - v0 * ux) ** 2 + (qy - by - v0 * uy) ** 2) < sizes:
        # the kicked ball would hit the agent: stop it short of (or carry it past) the body
        dd = abs((pos[i, 0] - bx) * ux + (pos[i, 1] - by) * uy)
        v0 = dd - sizes if v0 < dd else dd + sizes
    vdx = v0 * ux
    vdy = v0 * uy
    dopp = 1000.0
    for j in range(opp_first, opp_first + opp_count):
        dopp = min(dopp, math.sqrt((pos[j, 0] - bx) ** 2 + (pos[j, 1] - by) ** 2))
    if v0 > pr[L.BALL_SPEED_MAX]:
        s = rate * pr[L.MAX_POWER]
        tmp = -bvx * math.sin(dirn) + bvy * math.cos(dirn)
        a = dirn - math.asin(clamp(tmp / s, -1.0, 1.0))
        pred = math.sqrt((bvx + s * math.cos(a)) ** 2 + (bvy + s * math.sin(a)) ** 2)
        if pred > pr[L.WHEN_TO_KICK] * pr[L.BALL_ACCEL_MAX]:
            ut_accelerate_ball_to_velocity(i, vdx, vdy, pos, vel, body, ctype, carg1, carg2,
                                           n_players, pr)
        elif rate > pr[L.WHEN_TO_KICK] * pr[L.KICK_POWER_RATE]:
            ut_freeze_ball(i, pos, vel, body, ctype, carg1, carg2, n_players, pr)
        else:
            ut_kick_ball_close_to_body(i, 0.0, KICK_CLOSE_RATIO, pos, vel, body, ctype, carg1,
                                       carg2, n_players, pr)
        return
    power = math.sqrt((vdx - bvx) ** 2 + (vdy - bvy) ** 2) / rate
    if power <= KICK_TO_POWER_SLACK * pr[L.MAX_POWER] or (
            dopp < KICK_TO_OPP_DIST and power <= KICK_TO_POWER_OPP * pr[L.MAX_POWER]):
        ut_accelerate_ball_to_velocity(i, vdx, vdy, pos, vel, body, ctype, carg1, carg2,
                                       n_players, pr)
    else:
        ut_kick_ball_close_to_body(i, 0.0, KICK_CLOSE_RATIO, pos, vel, body, ctype, carg1, carg2,
                                   n_players, pr)


@njit(cache=True)
def ut_hold_ball(i, opp_first, opp_count, ratio, side, pos, vel, body, ctype, carg1, carg2,
                 n_players, pr):
    """holdBall(ratio): with the opponent closest to the ball within hold_taker_dist, aim the
    ball 45 degrees off the line from it through the agent, away from its heading; else
    straight ahead. If the ball already lies within hold_still_dist of (agent + ratio at that
    angle) and a turn to the opponent goal keeps it within 0.85 kickable distance, turn; else
    kickBallCloseToBody(angle, ratio). As in UT, the stay-still spot uses the body-relative
    angle as a global direction."""
    ball = n_players
    best = 1e18
    jbest = -1
    for j in range(opp_first, opp_first + opp_count):
        d = math.sqrt((pos[j, 0] - pos[ball, 0]) ** 2 + (pos[j, 1] - pos[ball, 1]) ** 2)
        if d < best:
            best = d
            jbest = j
    ang = 0.0
    if jbest >= 0 and best < pr[L.HOLD_TAKER_DIST]:
        a = math.atan2(pos[i, 1] - pos[jbest, 1], pos[i, 0] - pos[jbest, 0])
        sgn = -1.0 if norm_angle(body[jbest] - a) > 0.0 else 1.0  # -sign(); UvA sign(0) = -1
        ang = norm_angle(a + sgn * pr[L.HOLD_ANGLE_DEG] * DEG - body[i])
    sx = pos[i, 0] + ratio * math.cos(ang)
    sy = pos[i, 1] + ratio * math.sin(ang)
    if math.sqrt((pos[ball, 0] - sx) ** 2 + (pos[ball, 1] - sy) ** 2) < pr[L.HOLD_STILL_DIST]:
        ut_turn_body_to_point(i, side * PITCH_HALF_LENGTH, 0.0, 1, pos, vel, body, ctype, carg1,
                              carg2, pr)
        qx, qy, _, _ = ut_dash_state(0.0, pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1], body[i], pr)
        nbx = pos[ball, 0] + vel[ball, 0]
        nby = pos[ball, 1] + vel[ball, 1]
        if math.sqrt((qx - nbx) ** 2 + (qy - nby) ** 2) < HOLD_STAY_KICKABLE * pr[L.KICKABLE_DIST]:
            return
        ctype[i] = CMD_NONE
    ut_kick_ball_close_to_body(i, ang, ratio, pos, vel, body, ctype, carg1, carg2, n_players, pr)


@njit(cache=True, inline="always")
def ut_n_in_cone(first, count, width, sx, sy, ex, ey, pos):
    """getNrInSetInCone: players of first..first+count-1 in the cone from (sx, sy) to (ex, ey):
    within width x (distance along the line) of it, projecting between the ends, and closer to
    the start than the end is. A zero-length cone holds nobody."""
    lx = ex - sx
    ly = ey - sy
    ln = math.sqrt(lx * lx + ly * ly)
    if ln < 1e-12:
        return 0
    cnt = 0
    for k in range(first, first + count):
        qx = pos[k, 0] - sx
        qy = pos[k, 1] - sy
        s = (qx * lx + qy * ly) / ln
        if (abs(qx * ly - qy * lx) / ln < width * abs(s) and 0.0 <= s <= ln
                and math.sqrt(qx * qx + qy * qy) < ln):
            cnt += 1
    return cnt


@njit(cache=True)
def ut_get_open(i, n, m, bx, by, pos, vel, body, ctype, carg1, carg2, pr):
    """getOpenForPassFromInRectangle: the least congested grid point with no taker in the UT
    pass-lane cone from (bx, by); within 1.5 m turn to the ball, else moveToPos(point, 7 deg)."""
    half = pr[L.HALF_REGION]
    inner = half - pr[L.GETOPEN_BORDER] * 2.0 * half
    g = int(pr[L.GETOPEN_GRID])
    step = 2.0 * inner / (g - 1) if g > 1 else 0.0
    best = 1e18
    tx = 0.0
    ty = 0.0
    for gx in range(g):
        x = -inner + gx * step if g > 1 else 0.0
        for gy in range(g):
            y = -inner + gy * step if g > 1 else 0.0
            cong = 0.0
            for q in range(n + m):
                if q != i:
                    dq = math.sqrt((pos[q, 0] - x) ** 2 + (pos[q, 1] - y) ** 2)
                    cong += 1.0 / max(dq, 1e-9)
            if cong < best and ut_n_in_cone(n, m, pr[L.GETOPEN_LANE], bx, by, x, y, pos) == 0:
                best = cong
                tx = x
                ty = y
    ball = n + m
    if math.sqrt((tx - pos[i, 0]) ** 2 + (ty - pos[i, 1]) ** 2) < GETOPEN_BUFFER:
        ut_turn_body_to_point(i, pos[ball, 0], pos[ball, 1], 1, pos, vel, body, ctype, carg1,
                              carg2, pr)
    else:
        ut_move_to_pos(i, tx, ty, pr[L.WHEN_TO_TURN_DEG] * DEG, 0.0, pos, vel, body, ctype, carg1,
                       carg2, pr)


@njit(cache=True)
def ut_most_open_keeper(with_ball, n, m, pos):
    """markMostOpenOpponent's choice: the first keeper with the fewest takers in the pass-lane
    cone from keeper ``with_ball`` (whose own zero-length cone holds nobody)."""
    fewest = MAX_TEAMMATES
    k = with_ball
    for o in range(n):
        c = ut_n_in_cone(n, m, MARK_CONE, pos[with_ball, 0], pos[with_ball, 1], pos[o, 0],
                         pos[o, 1], pos)
        if c < fewest:
            fewest = c
            k = o
    return k


@njit(cache=True)
def ut_mark_most_open(j, with_ball, n, m, side, pos, vel, body, ctype, carg1, carg2, pr):
    """markMostOpenOpponent + mark(MARK_BALL, 4 m): mark the keeper with the fewest takers in
    the pass-lane cone from ``with_ball`` (ties and a zero-length cone: the lower index, so the
    ball holder itself when it comes first), at mark_dist toward the ball from 1 m before it."""
    ball = n + m
    k = ut_most_open_keeper(with_ball, n, m, pos)
    ox = pos[k, 0] - side * MARK_SHIFT  # BasicPlayer::getMarkingPosition, in the taker's frame
    oy = pos[k, 1]
    a = math.atan2(pos[ball, 1] - oy, pos[ball, 0] - ox)
    mx = ox + pr[L.MARK_DIST] * math.cos(a)
    my = oy + pr[L.MARK_DIST] * math.sin(a)
    mx = clamp(mx, -(PITCH_HALF_LENGTH - 2.0), PITCH_HALF_LENGTH - 2.0)
    if math.sqrt((mx - pos[j, 0]) ** 2 + (my - pos[j, 1]) ** 2) < MARK_TURN_DIST:
        a_opp = math.atan2(pos[k, 1] - pos[j, 1], pos[k, 0] - pos[j, 0])
        a_ball = math.atan2(pos[ball, 1] - pos[j, 1], pos[ball, 0] - pos[j, 0])
        rel = (a_ball - a_opp) % (2.0 * math.pi)  # isAngInInterval(ball, opp, opp + 180)
        a_opp += MARK_TURN_ANGLE if 0.0 < rel < math.pi else -MARK_TURN_ANGLE
        ut_turn_body_to_point(j, pos[j, 0] + math.cos(a_opp), pos[j, 1] + math.sin(a_opp), 1, pos,
                              vel, body, ctype, carg1, carg2, pr)
    else:
        ut_move_to_pos(j, mx, my, MARK_MOVE_TURN, MARK_MOVE_BACK, pos, vel, body, ctype, carg1,
                       carg2, pr)
