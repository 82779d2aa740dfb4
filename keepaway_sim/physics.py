"""Soccer-server (v9) physics kernels: the kick, dash and turn rules and the per-cycle motion.

Pure ``@njit`` functions over the flat world arrays of layout.py. Noise arrives as uniforms in
[0, 1) drawn by the caller (noise.py), so determinism never depends on numba's RNG. Angles:
body angles in radians; command arguments in the server's units (power, degrees).
"""

from __future__ import annotations

import math

from numba import njit

from keepaway_sim import layout as L

CMD_NONE = 0
CMD_DASH = 1
CMD_TURN = 2
CMD_KICK = 3

DEG = math.pi / 180.0


@njit(cache=True)
def norm_angle(a):
    """Wrap an angle in radians to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def clamp(x, lo, hi):
    """Clip x to [lo, hi]."""
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=True)
def kick_rate(px, py, body, bx, by, pr):
    """Ball acceleration per unit power: kick_power_rate*(1 - .25 dir_diff/pi - .25 gap/margin).

    Returns 0 when the ball is not kickable.
    """
    dx = bx - px
    dy = by - py
    d = math.sqrt(dx * dx + dy * dy)
    if d > pr[L.KICKABLE_DIST]:
        return 0.0
    dir_diff = abs(norm_angle(math.atan2(dy, dx) - body))
    gap = max(0.0, d - pr[L.PLAYER_SIZE] - pr[L.BALL_SIZE])
    return pr[L.KICK_POWER_RATE] * (1.0 - 0.25 * dir_diff / math.pi
                                    - 0.25 * gap / pr[L.KICKABLE_MARGIN])


@njit(cache=True)
def kick_accel(px, py, body, bx, by, power, direction_deg, pr):
    """Ball acceleration of kick(power, direction): along body + direction; 0 if not kickable."""
    power = clamp(power, pr[L.MIN_POWER], pr[L.MAX_POWER])
    direction = clamp(direction_deg, pr[L.MIN_MOMENT], pr[L.MAX_MOMENT]) * DEG
    eff = power * kick_rate(px, py, body, bx, by, pr)
    th = body + direction
    return eff * math.cos(th), eff * math.sin(th)


@njit(cache=True)
def dash_accel(body, power, pr):
    """Player acceleration of dash(power): effort * power * dash_power_rate along the body."""
    power = clamp(power, pr[L.MIN_POWER], pr[L.MAX_POWER])
    a = pr[L.EFFORT] * power * pr[L.DASH_POWER_RATE]
    return a * math.cos(body), a * math.sin(body)


@njit(cache=True)
def turn_angle(moment_deg, vx, vy, u, pr):
    """Body rotation (rad) of turn(moment): moment*(1 + rand) / (1 + inertia_moment*|v|)."""
    moment = clamp(moment_deg, pr[L.MIN_MOMENT], pr[L.MAX_MOMENT]) * DEG
    rnd = pr[L.PLAYER_RAND] * (2.0 * u - 1.0)
    speed = math.sqrt(vx * vx + vy * vy)
    return moment * (1.0 + rnd) / (1.0 + pr[L.INERTIA_MOMENT] * speed)


@njit(cache=True)
def apply_commands(pos, vel, body, acc, ctype, carg1, carg2, noise, off, n_players, pr):
    """Execute one body command per player into ``acc`` (kicks push the ball, dashes the player).

    Turns rotate ``body`` at once; turn noise uses noise[off + 2 + 2P + i].
    """
    ball = n_players
    for i in range(n_players):
        c = ctype[i]
        if c == CMD_KICK:
            ax, ay = kick_accel(pos[i, 0], pos[i, 1], body[i], pos[ball, 0], pos[ball, 1],
                                carg1[i], carg2[i], pr)
            acc[ball, 0] += ax
            acc[ball, 1] += ay
        elif c == CMD_DASH:
            ax, ay = dash_accel(body[i], carg1[i], pr)
            acc[i, 0] += ax
            acc[i, 1] += ay
        elif c == CMD_TURN:
            u = noise[off + 2 + 2 * n_players + i]
            body[i] = norm_angle(body[i] + turn_angle(carg1[i], vel[i, 0], vel[i, 1], u, pr))


@njit(cache=True)
def move_object(pos, vel, acc, j, amax, vmax, rand, decay, u0, u1):
    """Server motion of object j: clip a, v += a, clip |v|, add noise, pos += v, v *= decay."""
    ax = acc[j, 0]
    ay = acc[j, 1]
    a = math.sqrt(ax * ax + ay * ay)
    if a > amax:
        ax *= amax / a
        ay *= amax / a
    vx = vel[j, 0] + ax
    vy = vel[j, 1] + ay
    v = math.sqrt(vx * vx + vy * vy)
    if v > vmax:
        vx *= vmax / v
        vy *= vmax / v
        v = vmax
    r = rand * v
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
    move_object(pos, vel, acc, ball, pr[L.BALL_ACCEL_MAX], pr[L.BALL_SPEED_MAX],
                pr[L.BALL_RAND], pr[L.BALL_DECAY], noise[off], noise[off + 1])
    for i in range(n_players):
        move_object(pos, vel, acc, i, pr[L.PLAYER_ACCEL_MAX], pr[L.PLAYER_SPEED_MAX],
                    pr[L.PLAYER_RAND], pr[L.PLAYER_DECAY],
                    noise[off + 2 + 2 * i], noise[off + 3 + 2 * i])


@njit(cache=True)
def resolve_collisions(pos, vel, n_players, pr):
    """Separate overlapping objects along their centre line and multiply their velocities by -0.1.

    Player-player overlaps are split evenly; a ball overlapping a player is pushed out alone.
    A simplification of the server, which moves both objects back along their paths.
    """
    ball = n_players
    two_r = 2.0 * pr[L.PLAYER_SIZE]
    pb = pr[L.PLAYER_SIZE] + pr[L.BALL_SIZE]
    for i in range(n_players):
        for j in range(i + 1, n_players):
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            d = math.sqrt(dx * dx + dy * dy)
            if d < two_r:
                if d < 1e-9:
                    dx, dy, d = 1.0, 0.0, 1.0
                push = 0.5 * (two_r - d) / d
                pos[i, 0] -= dx * push
                pos[i, 1] -= dy * push
                pos[j, 0] += dx * push
                pos[j, 1] += dy * push
                for k in (i, j):
                    vel[k, 0] *= -0.1
                    vel[k, 1] *= -0.1
        dx = pos[ball, 0] - pos[i, 0]
        dy = pos[ball, 1] - pos[i, 1]
        d = math.sqrt(dx * dx + dy * dy)
        if d < pb:
            if d < 1e-9:
                dx, dy, d = 1.0, 0.0, 1.0
            push = (pb - d) / d
            pos[ball, 0] += dx * push
            pos[ball, 1] += dy * push
            vel[ball, 0] *= -0.1
            vel[ball, 1] *= -0.1
            vel[i, 0] *= -0.1
            vel[i, 1] *= -0.1
