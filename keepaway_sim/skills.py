"""Keepaway skills built on the low-level commands: go-to-point, intercept, hold, pass, get-open.

Each ``@njit`` skill writes one body command (type, arg1, arg2) for player i into the command
arrays; none moves anything directly. The formulas follow the UT Keepaway players (built on
UvA Trilearn) as summarised in shared/reference/keepaway.md, simplified where noted.
"""

from __future__ import annotations

import math

from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.physics import CMD_DASH, CMD_KICK, CMD_TURN, DEG, clamp, kick_rate, norm_angle

INTERCEPT_HORIZON = 60  # cycles looked ahead when predicting where a player meets the ball
MIN_TURN_THRESHOLD = 12.0 * DEG  # body error below which a player dashes instead of turning


@njit(cache=True)
def set_turn_to(i, angle, vel, ctype, carg1, carg2, pr):
    """Turn player i by ``angle`` (rad) relative to its body, pre-compensating for inertia."""
    speed = math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2)
    moment = angle / DEG * (1.0 + pr[L.INERTIA_MOMENT] * speed)
    ctype[i] = CMD_TURN
    carg1[i] = clamp(moment, pr[L.MIN_MOMENT], pr[L.MAX_MOMENT])
    carg2[i] = 0.0


@njit(cache=True)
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
    speed = min(pr[L.PLAYER_SPEED_MAX], pr[L.EFFORT] * pr[L.MAX_POWER] * pr[L.DASH_POWER_RATE]
                / (1.0 - pr[L.PLAYER_DECAY]))
    reach = 0.85 * pr[L.KICKABLE_DIST]
    cos_thr = math.cos(MIN_TURN_THRESHOLD)
    cb = math.cos(body[i])
    sb = math.sin(body[i])
    px = pos[i, 0]
    py = pos[i, 1]
    cx = pos[ball, 0]
    cy = pos[ball, 1]
    cvx = vel[ball, 0]
    cvy = vel[ball, 1]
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
        cvx *= pr[L.BALL_DECAY]
        cvy *= pr[L.BALL_DECAY]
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


@njit(cache=True)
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
