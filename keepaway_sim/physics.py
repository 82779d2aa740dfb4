"""Soccer-server physics kernels: kick, dash and turn rules, per-cycle motion, collisions.

v9 and server-12+ variants are chosen by ServerParams switches (params.py).

Pure ``@njit`` functions over the flat world arrays of layout.py. Noise arrives as uniforms in
[0, 1) drawn by the caller (noise.py), so determinism never depends on numba's RNG. Angles:
body angles in radians; command arguments in the server's units (power, degrees).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from keepaway_sim import layout as L

CMD_NONE = 0
CMD_DASH = 1
CMD_TURN = 2
CMD_KICK = 3

DEG = math.pi / 180.0


@njit(cache=True, inline="always")
def norm_angle(a):
    """Wrap an angle in radians to [-pi, pi)."""
    x = a + math.pi
    if 0.0 <= x < 2.0 * math.pi:  # x % 2 pi is x itself (bit for bit): skip the float modulo
        return x - math.pi
    return x % (2.0 * math.pi) - math.pi


@njit(cache=True, inline="always")
def clamp(x, lo, hi):
    """Clip x to [lo, hi]."""
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True, inline="always")
def kick_rate(px, py, body, bx, by, pr):
    """Ball acceleration per unit power: kick_power_rate*(1 - .25 dir_diff/pi - .25 gap/margin).

    Returns 0 when the ball is not kickable. As Player::kick, the gap (centre distance minus both
    radii) is not clipped at 0.
    """
    dx = bx - px
    dy = by - py
    d = math.sqrt(dx * dx + dy * dy)
    if d > pr[L.KICKABLE_DIST]:
        return 0.0
    dir_diff = abs(norm_angle(math.atan2(dy, dx) - body))
    gap = d - pr[L.PLAYER_SIZE] - pr[L.BALL_SIZE]
    return pr[L.KICK_POWER_RATE] * (1.0 - 0.25 * dir_diff / math.pi
                                    - 0.25 * gap / pr[L.KICKABLE_MARGIN])


@njit(cache=True, inline="always")
def kick_accel(px, py, body, bx, by, power, direction_deg, pr):
    """Ball acceleration of kick(power, direction): along body + direction; 0 if not kickable."""
    power = clamp(power, pr[L.MIN_POWER], pr[L.MAX_POWER])
    direction = clamp(direction_deg, pr[L.MIN_MOMENT], pr[L.MAX_MOMENT]) * DEG
    eff = power * kick_rate(px, py, body, bx, by, pr)
    th = body + direction
    return eff * math.cos(th), eff * math.sin(th)


@njit(cache=True)
def kick_noise(px, py, body, bx, by, bvx, bvy, power, u0, u1, pr):
    """Noise added to a kick's acceleration (ServerParams.kick_noise); (0, 0) if not kickable.

    rcssserver src/player.cpp Player::kick: the v12+ formula is live code, the v9 one the
    commented-out "pfr 8/14/00" block it replaced.
    """
    dx = bx - px
    dy = by - py
    d = math.sqrt(dx * dx + dy * dy)
    if pr[L.KICK_RAND] <= 0.0 or d > pr[L.KICKABLE_DIST]:
        return 0.0, 0.0
    power = clamp(power, pr[L.MIN_POWER], pr[L.MAX_POWER])
    if pr[L.KICK_NOISE] == 0.0:
        r = pr[L.KICK_RAND] * power / pr[L.MAX_POWER]
        return r * (2.0 * u0 - 1.0), r * (2.0 * u1 - 1.0)
    dir_diff = abs(norm_angle(math.atan2(dy, dx) - body))
    gap = d - pr[L.PLAYER_SIZE] - pr[L.BALL_SIZE]
    pos_rate = 0.5 + 0.25 * (dir_diff / math.pi + gap / pr[L.KICKABLE_MARGIN])
    speed_rate = 0.5 + 0.5 * (math.sqrt(bvx * bvx + bvy * bvy)
                              / (pr[L.BALL_SPEED_MAX] * pr[L.BALL_DECAY]))
    max_rand = pr[L.KICK_RAND] * (power / pr[L.MAX_POWER]) * (pos_rate + speed_rate)
    r = max_rand * u0
    th = math.pi * (2.0 * u1 - 1.0)
    return r * math.cos(th), r * math.sin(th)


@njit(cache=True, inline="always")
def dash_accel(body, power, pr, effort=-1.0):
    """Player acceleration of dash(power): effort * power * dash_power_rate along the body.

    power is clipped to [min_dash_power, max_dash_power]; a negative power accelerates backwards
    (Player::dash: |effective power| along body + 180 degrees). effort < 0: ServerParams.effort.
    """
    power = clamp(power, pr[L.MIN_DASH_POWER], pr[L.MAX_DASH_POWER])
    e = pr[L.EFFORT] if effort < 0.0 else effort
    a = e * power * pr[L.DASH_POWER_RATE]
    return a * math.cos(body), a * math.sin(body)


@njit(cache=True, inline="always")
def turn_angle(moment_deg, vx, vy, u, pr):
    """Body rotation (rad) of turn(moment): moment*(1 + rand) / (1 + inertia_moment*|v|)."""
    moment = clamp(moment_deg, pr[L.MIN_MOMENT], pr[L.MAX_MOMENT]) * DEG
    rnd = pr[L.PLAYER_RAND] * (2.0 * u - 1.0)
    speed = math.sqrt(vx * vx + vy * vy)
    return moment * (1.0 + rnd) / (1.0 + pr[L.INERTIA_MOMENT] * speed)


@njit(cache=True)
def apply_commands(pos, vel, body, acc, ctype, carg1, carg2, noise, off, n_players, pr,
                   kick_off=-1, effort=None):
    """Execute one body command per player into ``acc`` (kicks push the ball, dashes the player).

    Turns rotate ``body`` at once; turn noise uses noise[off + 2 + 2P + i], player i's kick
    noise noise[kick_off + 2i : kick_off + 2i + 2]; ``effort`` (P,): each player's dash effort
    (stamina.py), None: ServerParams.effort.
    """
    ball = n_players
    for i in range(n_players):
        c = ctype[i]
        if c == CMD_KICK:
            ax, ay = kick_accel(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1],
                                carg1[i], carg2[i], pr)
            if kick_off >= 0:
                nx, ny = kick_noise(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1],
                                    vel[ball, 0], vel[ball, 1], carg1[i],
                                    noise[kick_off + 2 * i], noise[kick_off + 2 * i + 1], pr)
                ax += nx
                ay += ny
            acc[ball, 0] += ax
            acc[ball, 1] += ay
        elif c == CMD_DASH:
            if effort is None:
                ax, ay = dash_accel(body[i], carg1[i], pr)
            else:
                ax, ay = dash_accel(body[i], carg1[i], pr, effort[i])
            acc[i, 0] += ax
            acc[i, 1] += ay
        elif c == CMD_TURN:
            u = noise[off + 2 + 2 * n_players + i]
            body[i] = norm_angle(body[i] + turn_angle(carg1[i], vel[i, 0], vel[i, 1], u, pr))


@njit(cache=True)
def move_object(pos, vel, acc, j, amax, vmax, rand, decay, u0, u1, polar):
    """Server motion of object j (MPObject::_inc): if accelerated, clip a, v += a, clip |v|;
    add noise (per axis, or polar when ``polar``); pos += v; v *= decay; a = 0."""
    ax = acc[j, 0]
    ay = acc[j, 1]
    vx = vel[j, 0]
    vy = vel[j, 1]
    if ax != 0.0 or ay != 0.0:
        a = math.sqrt(ax * ax + ay * ay)
        if a > amax:
            ax *= amax / a
            ay *= amax / a
        vx += ax
        vy += ay
        v = math.sqrt(vx * vx + vy * vy)
        if v > vmax:
            vx *= vmax / v
            vy *= vmax / v
    r = rand * math.sqrt(vx * vx + vy * vy)
    if polar:
        rr = r * u0
        th = math.pi * (2.0 * u1 - 1.0)
        vx += rr * math.cos(th)
        vy += rr * math.sin(th)
    else:
        vx += r * (2.0 * u0 - 1.0)
        vy += r * (2.0 * u1 - 1.0)
    pos[j, 0] += vx
    pos[j, 1] += vy
    vel[j, 0] = vx * decay
    vel[j, 1] = vy * decay
    acc[j, 0] = 0.0
    acc[j, 1] = 0.0


@njit(cache=True)
def move_all(pos, vel, acc, noise, off, n_players, pr):
    """Move the ball (noise[off:off+2]) and every player (noise[off+2+2i : off+4+2i])."""
    ball = n_players
    polar = pr[L.MOVEMENT_NOISE] != 0.0
    move_object(pos, vel, acc, ball, pr[L.BALL_ACCEL_MAX], pr[L.BALL_SPEED_MAX],
                pr[L.BALL_RAND], pr[L.BALL_DECAY], noise[off], noise[off + 1], polar)
    for i in range(n_players):
        move_object(pos, vel, acc, i, pr[L.PLAYER_ACCEL_MAX], pr[L.PLAYER_SPEED_MAX],
                    pr[L.PLAYER_RAND], pr[L.PLAYER_DECAY],
                    noise[off + 2 + 2 * i], noise[off + 3 + 2 * i], polar)


COLLISION_EPS = 1.0e-10  # rcssserver's EPS, added to the separation distance
COLLISION_MAX_LOOPS = 10  # Stadium::collisions' max_loop


@njit(cache=True)
def _separate(pos, a, b, ra, rb, cpos, ccount):
    """Stadium::calcCollisionPos: a and b moved apart symmetrically about their midpoint to a
    centre distance of ra + rb (+EPS, grown by 0.01% until clear); targets accumulate in cpos."""
    mx = 0.5 * (pos[a, 0] + pos[b, 0])
    my = 0.5 * (pos[a, 1] + pos[b, 1])
    ax = pos[a, 0] - mx
    ay = pos[a, 1] - my
    half = 0.5 * (ra + rb) + COLLISION_EPS
    d = math.sqrt(ax * ax + ay * ay)
    if d < COLLISION_EPS:
        # on top of each other: the server picks a random angle; a fixed one keeps the
        # noise count per cycle fixed (exact coincidence does not occur under noise)
        ax, ay = half, 0.0
    else:
        ax *= half / d
        ay *= half / d
    bx, by = -ax, -ay
    lim2 = (ra + rb) * (ra + rb)
    count = 0
    while (2.0 * ax) ** 2 + (2.0 * ay) ** 2 < lim2 and count < 10:
        ax *= 1.0001
        ay *= 1.0001
        bx *= 1.0001
        by *= 1.0001
        count += 1
    cpos[a, 0] += mx + ax
    cpos[a, 1] += my + ay
    cpos[b, 0] += mx + bx
    cpos[b, 1] += my + by
    ccount[a] += 1
    ccount[b] += 1


@njit(cache=True)
def _any_overlap(pos, n_players, pr):
    ball = n_players
    rp = pr[L.PLAYER_SIZE]
    rb = pr[L.BALL_SIZE]
    for i in range(n_players):
        dx = pos[ball, 0] - pos[i, 0]
        dy = pos[ball, 1] - pos[i, 1]
        if dx * dx + dy * dy < (rb + rp) * (rb + rp):
            return True
        for j in range(i + 1, n_players):
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            if dx * dx + dy * dy < 4.0 * rp * rp:
                return True
    return False


@njit(cache=True)
def resolve_collisions(pos, vel, n_players, pr):
    """Stadium::collisions (rcssserver src/stadium.cpp): every overlapping pair (ball-player,
    player-player) is moved apart symmetrically, each object going to the mean of its targets;
    passes repeat while anything overlapped, at most 10; then every object that collided has its
    velocity multiplied by -0.1 once."""
    ball = n_players
    n_obj = n_players + 1
    if not _any_overlap(pos, n_players, pr):
        return
    cpos = np.zeros((n_obj, 2))
    ccount = np.zeros(n_obj, dtype=np.int64)
    collided = np.zeros(n_obj, dtype=np.bool_)
    rp = pr[L.PLAYER_SIZE]
    rb = pr[L.BALL_SIZE]
    for _ in range(COLLISION_MAX_LOOPS):
        col = False
        for k in range(n_obj):
            cpos[k, 0] = 0.0
            cpos[k, 1] = 0.0
            ccount[k] = 0
        for i in range(n_players):
            dx = pos[ball, 0] - pos[i, 0]
            dy = pos[ball, 1] - pos[i, 1]
            if dx * dx + dy * dy < (rb + rp) * (rb + rp):
                col = True
                _separate(pos, ball, i, rb, rp, cpos, ccount)
        for i in range(n_players - 1):
            for j in range(i + 1, n_players):
                dx = pos[j, 0] - pos[i, 0]
                dy = pos[j, 1] - pos[i, 1]
                if dx * dx + dy * dy < 4.0 * rp * rp:
                    col = True
                    _separate(pos, i, j, rp, rp, cpos, ccount)
        for k in range(n_obj):
            if ccount[k] > 0:
                pos[k, 0] = cpos[k, 0] / ccount[k]
                pos[k, 1] = cpos[k, 1] / ccount[k]
                collided[k] = True
        if not col:
            break
    for k in range(n_obj):
        if collided[k]:
            vel[k, 0] *= -0.1
            vel[k, 1] *= -0.1
