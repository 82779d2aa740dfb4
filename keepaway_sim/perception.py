"""Each player's world model, built from the soccer server's see and sense_body messages.

Arrays (layout.py): ``wpos``/``wvel`` (P, P+1, 2), ``wbody`` (P, P), ``wconf`` (P, P+1) and
``wphase`` (P,) int; row a is player a's belief about every player and the ball. Skills and
decisions read row a only (``wpos[a]`` has the world's layout); physics and referee read the truth.

Sources (read through the project's search tool):
- rcssserver ``synctimer.cpp``: in synch mode visuals are sent every send_step/4 = 37.5 ms of
  the 10 ms loop (lcm 300 ms: at 0, 40, 80 | 120, 150, 190 | 230, 270), a new cycle at 0, 100,
  200, think at 100k + synch_offset (80, keepaway.sh); ``visualsenderplayer.cpp`` (V8, used by
  the UT players' protocol 12): a player gets every 4th visual tick (normal width, high
  quality), counted from when it connected, so with phase f = ticks before its first see:
  f=0 sees in cycles A, B; f=1 in A and B after B's think (used in C); f=2 in A, C; f=3 in B, C.
  Distances Quantize(exp(Quantize(log(d + EPS), quantize_step)), 0.1) with Quantize(v, q) =
  rint(v / q) * q, directions and body directions rint to whole degrees; dist_chg = qd *
  Quantize(dist_chg / d, 0.02) and dir_chg = Quantize(dir_chg, 0.1) from the true relative
  velocity; beyond unum_far_length 20 m the change fields (ball) or the player number (with
  the change fields and body direction) are left out with probability (qd - 20) / 20, beyond
  team_far_length 40 m the team with probability (qd - 40) / 20. ``bodysender.cpp`` (V6+):
  speed Quantize(|v|, 0.01), its direction truncated to degrees relative to the face.
- UT Keepaway / UvA Trilearn ``WorldModelUpdate.cc``: after each sense_body the agent moves by
  the sensed speed / player_decay (its body angle by its own turn), the ball rolls (or takes
  the agent's own kick), and every player above the confidence threshold is predicted:
  teammates except number 1 roll out, the opponent fastest to the ball steps 0.3 m towards it,
  the others shift 0.25 (0.5 if the ball's x speed is beyond 1) m along the ball's x
  direction; after a see the seen objects are placed from the quantised relative position,
  velocities from the change fields (the ball's averaged with the prediction when within
  2 * ball_rand * speed per axis, zeroed when an opponent can kick it, capped at the speed
  limits), players without a number are mapped to the nearest unseen player of their team.
  Confidence = 1 - (cycles since seen) / 100; players are predicted above 0.88
  (PlayerSettings player_conf_thr), the ball is trusted above 0.90 (ball_conf_thr).
  updateAgentAndBallAfterSense also detects the agent's collisions (sensed_collision; the ball
  then bounces in the world model as in the server: KeepawayParams.wm_collision).
- The Keepaway start script (tjpalmer/keepaway keepaway.sh, unrestricted_vision=1) runs the
  server with visible_angle 360, so VisualSenderPlayer's view cone (|direction| < visible
  angle / 2) holds every object: there is no view cone or neck to model here.
- The agent's own position and neck angle at a see (KeepawayParams.wm_localisation, on):
  WorldModel::calculateStateAgent's particle filter over the 55 flags (the section "the agent's
  own position from the flags" below; the particles in ``wloc``, their drand48 draws from each
  player's own seeded stream, noise.localisation_states). Off: the true position, the neck
  angle the true one rounded to a degree (the error the furthest line's direction leaves).
``perception = "exact"`` keeps the timing and prediction but passes values unquantised (and the
true own position); ``"full"`` gives every player the truth every cycle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.physics import CMD_DASH, CMD_KICK, CMD_TURN, DEG, clamp, kick_accel, norm_angle
from keepaway_sim.skills import (EPS, M_KICK, _dash_cs, intercept_params, intercept_s,
                                 move_params)

QUANTIZE_STEP = 0.1          # server quantize_step (players and ball)
DIST_ROUND = 0.1             # outer quantisation of distances
CHG_STEP = 0.02              # relative distance-change quantisation
DIR_CHG_STEP = 0.1           # direction-change quantisation (degrees)
SPEED_STEP = 0.01            # sense_body speed quantisation
SERVER_EPS = 1.0e-10
UNUM_FAR_LENGTH = 20.0
UNUM_TOO_FAR_LENGTH = 40.0
TEAM_FAR_LENGTH = 40.0
TEAM_TOO_FAR_LENGTH = 60.0
CONF_DECAY = 0.01            # Object::getConfidence: 1 - cycles since seen / 100
PLAYER_CONF_THR = 0.88       # PlayerSettings: dPlayerConfThr
BALL_CONF_THR = 0.90         # PlayerSettings: dBallConfThr
OPP_STEP_FASTEST = 0.3       # fastest opponent's predicted step towards the ball (m)
COLL_STILL_DIST = 0.8        # updateAgentAndBallAfterSense: a stopped agent this close to the ball
COLL_NEAR_EXTRA = 0.5        # ... a reversed agent within kickable distance + this of the ball
COLL_SMALL_VEL = 0.08        # ... per-axis speed counted as a sign change (error range)
COLL_SLOWED = 0.25           # ... sensed speed below this share of the predicted one
COLL_MOVING = 0.01           # ... predicted speed above which a zero sensed speed is a stop
COLL_BALL_GAP = 0.2          # updateBallForCollision: the ball is put this far from the agent
COLL_BALL_VEL = -0.1         # ... and its velocity multiplied by this (as the server does)
N_PHASES = 4                 # visual ticks per see at normal width, high quality


@njit(cache=True)
def make_world_model(n, m):
    """Zeroed world-model arrays (wpos, wvel, wbody, wconf, wphase, wloc) for one game (wloc's
    drand48 states zero: see noise.localisation_states for a game's seeded ones)."""
    p = n + m
    return (np.zeros((p, p + 1, 2)), np.zeros((p, p + 1, 2)), np.zeros((p, p)),
            np.zeros((p, p + 1)), np.zeros(p, dtype=np.int64), np.zeros((p, LOC_SIZE)))


@njit(cache=True)
def copy_truth(pos, vel, body, n, m, wpos, wvel, wbody, wconf):
    """Every player's belief := the true state, fully confident (full-state mode)."""
    p = n + m
    for a in range(p):
        for j in range(p + 1):
            wpos[a, j, 0] = pos[j, 0]
            wpos[a, j, 1] = pos[j, 1]
            wvel[a, j, 0] = vel[j, 0]
            wvel[a, j, 1] = vel[j, 1]
            wconf[a, j] = 1.0
        for j in range(p):
            wbody[a, j] = body[j]


@njit(cache=True)
def mark_deciders(ist, wpos, wconf, n, m, pr):
    """Keepers that decide: not following a pass through, episode on, ball kickable in their
    own world model (the UT keeper decides when WM->isBallKickable()) and, with
    ut_reset_episode, known (below ball_conf_thr KeepawayPlayer::keeper searches the ball)."""
    ball = n + m
    dec = L.LAST_DEC + n
    kd2 = pr[L.KICKABLE_DIST] * pr[L.KICKABLE_DIST]  # referee.kickable, on scalars
    known = pr[L.UT_RESET_EPISODE] == 0.0  # (perception "full": every confidence is 1)
    for i in range(n):
        dx = wpos[i, ball, 0] - wpos[i, i, 0]
        dy = wpos[i, ball, 1] - wpos[i, i, 1]
        ist[dec + i] = 1 if (ist[L.DONE] == 0 and i != ist[L.PASSER]
                             and dx * dx + dy * dy <= kd2
                             and (known or wconf[i, ball] >= BALL_CONF_THR)) else 0


# ---- the server's quantisation ----
@njit(cache=True, inline="always")
def quantize(v, q):
    """Server Quantize: rint(v / q) * q (rint rounds half to even)."""
    return np.rint(v / q) * q


@njit(cache=True, inline="always")
def quant_dist(d, qstep):
    """Distance as the server sends it: Quantize(exp(Quantize(log(d + EPS), qstep)), 0.1)."""
    return quantize(math.exp(quantize(math.log(d + SERVER_EPS), qstep)), DIST_ROUND)


@njit(cache=True, inline="always")
def quant_deg(rad):
    """Direction as the server sends it (Rad2IDegRound): whole degrees, rounded."""
    return np.rint(rad / DEG)


@njit(cache=True, inline="always")
def trunc_deg(rad):
    """sense_body speed direction (Rad2IDeg): whole degrees, truncated towards zero."""
    return float(int(rad / DEG))


@njit(cache=True, inline="always")
def change_fields(rx, ry, d, qd, rvx, rvy, exact):
    """dist_chg, dir_chg (deg) of an object at relative (rx, ry), true distance d, sent
    distance qd, relative velocity (rvx, rvy) (VisualSenderPlayerV1::calcVel)."""
    if d == 0.0:
        return 0.0, 0.0
    ex = rx / d
    ey = ry / d
    dist_chg = rvx * ex + rvy * ey
    dir_chg = (rvy * ex - rvx * ey) / d / DEG
    if exact:
        return dist_chg, dir_chg
    dir_chg = 0.0 if dir_chg == 0.0 else quantize(dir_chg, DIR_CHG_STEP)
    return qd * quantize(dist_chg / d, CHG_STEP), dir_chg


@njit(cache=True, inline="always")
def sees_now(phase, t):
    """True if a player of this phase gets a see of cycle t's state before deciding in t."""
    c = t % 3
    if c == 0:
        return phase <= 2
    if c == 1:
        return phase == 0 or phase == 3
    return phase == 2 or phase == 3


@njit(cache=True, inline="always")
def sees_late(phase, t):
    """True if its see of cycle t's state arrives after t's decision (phase 1, cycle B)."""
    return phase == 1 and t % 3 == 1


# ---- sense_body ----
@njit(cache=True, inline="always")
def sensed_velocity(a, pos, vel, body, wbody, exact):
    """Agent a's own velocity from sense_body: quantised speed, direction truncated to degrees
    relative to its face, made global with its believed neck angle."""
    vx = vel[a, 0]
    vy = vel[a, 1]
    speed = math.sqrt(vx * vx + vy * vy)
    rel = _wrap(math.atan2(vy, vx) - body[a])
    if exact:
        th = rel + body[a]
    else:
        speed = quantize(speed, SPEED_STEP)
        th = trunc_deg(rel) * DEG + wbody[a, a]
    return speed * math.cos(th), speed * math.sin(th)


@njit(cache=True, inline="always")
def fastest_opponent(a, n, m, wpos, wvel, wbody, pr):
    """Opponent of player a that reaches the ball soonest in a's world model."""
    first = n if a < n else 0
    count = m if a < n else n
    ball = n + m
    speed, reach, decay = intercept_params(pr)
    bx = wpos[a, ball, 0]
    by = wpos[a, ball, 1]
    bvx = wvel[a, ball, 0]
    bvy = wvel[a, ball, 1]
    best = 1e18
    k = -1
    for j in range(first, first + count):
        t, x, y = intercept_s(wpos[a, j, 0], wpos[a, j, 1], wbody[a, j], bx, by, bvx, bvy, speed,
                              reach, decay)
        if t < best:
            best = t
            k = j
    return k


@njit(cache=True, inline="always")
def _sgn(x):
    """UvA sign(): 1 for x > 0, else -1."""
    return 1 if x > 0.0 else -1


@njit(cache=True)
def sensed_collision(ct, arg1, px, py, vx, vy, b_cmd, bx, by, svx, svy, touch, mp):
    """UT updateAgentAndBallAfterSense's collision test for an agent whose command (type ct,
    first argument arg1) moved it from its believed position (px, py) and velocity (vx, vy)
    with body b_cmd, the ball believed at (bx, by): (collided, distance of the predicted
    position to the ball, predicted x, y). A dash or turn is predicted
    (predictStateAfterCommand); after a kick or no command the velocity stays last cycle's.
    Collided: sensed speed (svx, svy) ~0 while a move was predicted and the ball within 0.8 m,
    or ~0 with the ball overlapping (touch = player_size + ball_size), or reversed on both axes
    (or within 0.08) and below a quarter of the prediction with the ball within kickable +
    0.5 m (mp = skills.move_params). sense_update then involves the ball if it is closer than
    every other player believed (conf >= 0.88). Scalars only (no array references)."""
    if ct == CMD_DASH:
        px, py, vx, vy = _dash_cs(arg1, px, py, vx, vy, math.cos(b_cmd), math.sin(b_cmd), mp)
    elif ct == CMD_TURN:
        px, py, vx, vy = _dash_cs(0.0, px, py, vx, vy, math.cos(b_cmd), math.sin(b_cmd), mp)
    dball = math.sqrt((px - bx) ** 2 + (py - by) ** 2)
    sn = math.sqrt(svx * svx + svy * svy)
    sp = math.sqrt(vx * vx + vy * vy)
    hit = ((sn < EPS and sp > COLL_MOVING and dball < COLL_STILL_DIST)
           or (dball < touch and sn < EPS)
           or (dball < mp[M_KICK] + COLL_NEAR_EXTRA and sn > EPS
               and (_sgn(vx) != _sgn(svx) or abs(vx) < COLL_SMALL_VEL)
               and (_sgn(vy) != _sgn(svy) or abs(vy) < COLL_SMALL_VEL)
               and sn < COLL_SLOWED * sp))
    return hit, dball, px, py


@njit(cache=True)
def sense_update(a, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, ctype, carg1,
                 carg2, predict_players, exact):
    """updateAfterSenseMessage of agent a: own state from sense_body, the ball and (if asked)
    the other players predicted one cycle (module docstring)."""
    sense_players(1 << a, (1 << a) if predict_players else 0, pos, vel, body, n, m, pr, wpos,
                  wvel, wbody, wconf, wloc, ctype, carg1, carg2, exact)


@njit(cache=True)
def sense_players(who, predict, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, ctype,
                  carg1, carg2, exact):
    """sense_update of every agent a with bit a of ``who`` set, its other players predicted if
    bit a of ``predict`` is set. An agent's update reads the truth and writes only its own row
    of the world model, so the order of the agents does not matter; one call per cycle (numba
    counts the references of every array argument of a call, atomically)."""
    p = n + m
    ball = p
    for a in range(p):
        if not (who >> a) & 1:
            continue
        predict_players = ((predict >> a) & 1) == 1
        b_cmd = wbody[a, a]  # the body its command was sent with
        # own body angle: the turn it sent, at the speed it believed it had
        if ctype[a] == CMD_TURN:
            speed = math.sqrt(wvel[a, a, 0] ** 2 + wvel[a, a, 1] ** 2)
            moment = clamp(carg1[a], pr[L.MIN_MOMENT], pr[L.MAX_MOMENT]) * DEG
            wbody[a, a] = norm_angle(wbody[a, a] + moment / (1.0 + pr[L.INERTIA_MOMENT] * speed))
        # ball: its own kick if it kicked a ball it believed kickable, else it rolls
        kd2 = pr[L.KICKABLE_DIST] * pr[L.KICKABLE_DIST]  # referee.kickable, on scalars
        kx = wpos[a, ball, 0] - wpos[a, a, 0]
        ky = wpos[a, ball, 1] - wpos[a, a, 1]
        kicked = ctype[a] == CMD_KICK and kx * kx + ky * ky <= kd2
        if kicked:
            power = carg1[a]
            kdir = carg2[a]
            if pr[L.UT_INT_COMMANDS] > 0.0:  # predictBallInfoAfterCommand's (int) casts
                power = float(int(power))
                kdir = float(int(kdir))
            ax, ay = kick_accel(wpos[a, a, 0], wpos[a, a, 1], wbody[a, a], wpos[a, ball, 0],
                                wpos[a, ball, 1], power, kdir, pr)
            bvx = wvel[a, ball, 0] + ax
            bvy = wvel[a, ball, 1] + ay
            s = math.sqrt(bvx * bvx + bvy * bvy)
            if s > pr[L.BALL_SPEED_MAX]:
                bvx *= pr[L.BALL_SPEED_MAX] / s
                bvy *= pr[L.BALL_SPEED_MAX] / s
            wvel[a, ball, 0] = bvx
            wvel[a, ball, 1] = bvy
        wpos[a, ball, 0] += wvel[a, ball, 0]
        wpos[a, ball, 1] += wvel[a, ball, 1]
        wvel[a, ball, 0] *= pr[L.BALL_DECAY]
        wvel[a, ball, 1] *= pr[L.BALL_DECAY]
        if not kicked:
            first = n if a < n else 0
            count = m if a < n else n
            bx = wpos[a, ball, 0]
            by = wpos[a, ball, 1]
            for j in range(first, first + count):
                dx = bx - wpos[a, j, 0]
                dy = by - wpos[a, j, 1]
                if dx * dx + dy * dy <= kd2:  # an opponent has it: the ball stops
                    wvel[a, ball, 0] = 0.0
                    wvel[a, ball, 1] = 0.0
                    break
        # own position: moved by the sensed speed / decay; velocity = the sensed one; after a
        # collision (KeepawayParams.wm_collision) the command's prediction, and the ball bounced
        svx, svy = sensed_velocity(a, pos, vel, body, wbody, exact)
        hit = False
        with_ball = False
        px = 0.0
        py = 0.0
        if pr[L.WM_COLLISION] > 0.0:
            hit, dball, px, py = sensed_collision(
                ctype[a], carg1[a], wpos[a, a, 0], wpos[a, a, 1], wvel[a, a, 0], wvel[a, a, 1],
                b_cmd, wpos[a, ball, 0], wpos[a, ball, 1], svx, svy,
                pr[L.PLAYER_SIZE] + pr[L.BALL_SIZE], move_params(pr))
            if hit:
                # getClosestInSetTo(OBJECT_SET_PLAYERS, agent): UvA's start value
                dplayer = 1000.0
                for j in range(n + m):
                    if j != a and wconf[a, j] >= PLAYER_CONF_THR:
                        dplayer = min(dplayer, math.sqrt((wpos[a, j, 0] - wpos[a, a, 0]) ** 2
                                                         + (wpos[a, j, 1] - wpos[a, a, 1]) ** 2))
                with_ball = dball < dplayer
        if hit:
            if with_ball:  # updateBallForCollision
                ang = math.atan2(wpos[a, ball, 1] - py, wpos[a, ball, 0] - px)
                wpos[a, ball, 0] = px + COLL_BALL_GAP * math.cos(ang)
                wpos[a, ball, 1] = py + COLL_BALL_GAP * math.sin(ang)
                wvel[a, ball, 0] *= COLL_BALL_VEL
                wvel[a, ball, 1] *= COLL_BALL_VEL
            wpos[a, a, 0] = px
            wpos[a, a, 1] = py
        else:
            wpos[a, a, 0] += svx / pr[L.PLAYER_DECAY]
            wpos[a, a, 1] += svy / pr[L.PLAYER_DECAY]
        wvel[a, a, 0] = svx
        wvel[a, a, 1] = svy
        if not exact and pr[L.WM_LOCALISATION] > 0.0:
            # updateParticlesAgent(vel, true): the sensed velocity itself (UT adds vel after
            # predictStateAfterDash decayed it; the next see replaces it by velocity / decay)
            move_particles(wloc[a], svx, svy, True)
        # other players
        own_first = 0 if a < n else n
        own_count = n if a < n else m
        fast = -2
        bvx = wvel[a, ball, 0]
        for j in range(p):
            if j == a or wconf[a, j] < PLAYER_CONF_THR:
                continue
            teammate = own_first <= j < own_first + own_count
            if predict_players:
                if teammate:
                    if j != own_first:  # Trilearn never predicts teammate number 1
                        wpos[a, j, 0] += wvel[a, j, 0]
                        wpos[a, j, 1] += wvel[a, j, 1]
                else:
                    if fast == -2:
                        fast = fastest_opponent(a, n, m, wpos, wvel, wbody, pr)
                    if j == fast:
                        ang = math.atan2(wpos[a, ball, 1] - wpos[a, j, 1],
                                         wpos[a, ball, 0] - wpos[a, j, 0])
                        wpos[a, j, 0] += OPP_STEP_FASTEST * math.cos(ang)
                        wpos[a, j, 1] += OPP_STEP_FASTEST * math.sin(ang)
                    elif bvx > 0.0:
                        wpos[a, j, 0] += 0.5 if bvx > 1.0 else 0.25
                    else:
                        wpos[a, j, 0] -= 0.5 if bvx < -1.0 else 0.25
            if not teammate or j != own_first:
                wvel[a, j, 0] *= pr[L.PLAYER_DECAY]
                wvel[a, j, 1] *= pr[L.PLAYER_DECAY]


# ---- see ----
# cos/sin of whole degrees 0..359 and exp of the quantised log-distances, for the hot loop
# (built with libm's exp, as the server's std::exp)
COS_DEG = np.array([math.cos(k * math.pi / 180.0) for k in range(360)])
SIN_DEG = np.array([math.sin(k * math.pi / 180.0) for k in range(360)])
_EXP_LO = -240
EXP_Q = np.array([math.exp(k * QUANTIZE_STEP) for k in range(_EXP_LO, 80)])


@njit(cache=True, inline="always")
def _wrap(a):
    """norm_angle for |a| < 3 pi without a floating modulo."""
    if a >= math.pi:
        return a - 2.0 * math.pi
    if a < -math.pi:
        return a + 2.0 * math.pi
    return a


@njit(cache=True, inline="always")
def _quant_dist_fast(d):
    """quant_dist(d, QUANTIZE_STEP) with the exp looked up (the same value)."""
    k = int(np.rint(math.log(d + SERVER_EPS) / QUANTIZE_STEP))
    if k < _EXP_LO or k >= _EXP_LO + EXP_Q.shape[0]:
        return quant_dist(d, QUANTIZE_STEP)
    return np.rint(EXP_Q[k - _EXP_LO] / DIST_ROUND) * DIST_ROUND


@njit(cache=True, inline="always")
def _look(pos, a, j, ba, neck, neck_deg, exact):
    """What a's see says about object j: relative offset, true and sent distance, sent
    direction (cos/sin relative to the neck and global with the believed neck)."""
    return _look_s(pos[j, 0] - pos[a, 0], pos[j, 1] - pos[a, 1], ba, neck, neck_deg, exact)


@njit(cache=True, inline="always")
def _look_s(rx, ry, ba, neck, neck_deg, exact):
    """_look of an object at the relative offset (rx, ry) (scalars only)."""
    d = math.sqrt(rx * rx + ry * ry)
    rel = _wrap(math.atan2(ry, rx) - ba)
    if exact:
        return (rx, ry, d, d, math.cos(rel), math.sin(rel), math.cos(rel + neck),
                math.sin(rel + neck))
    qdeg = int(np.rint(rel / DEG))
    g = (qdeg + neck_deg) % 360
    return (rx, ry, d, _quant_dist_fast(d), COS_DEG[qdeg % 360], SIN_DEG[qdeg % 360],
            COS_DEG[g], SIN_DEG[g])


@njit(cache=True, inline="always")
def _seen_s(rx, ry, ba, neck, neck_deg, exact, loc, cn, sn, ox, oy):
    """_look_s plus where the see puts the object: from (ox, oy), at the sent distance along the
    sent direction turned by the neck (by its flag estimate, cos/sin cn, sn, when localised)."""
    rx, ry, d, qd, cq, sq, cg, sg = _look_s(rx, ry, ba, neck, neck_deg, exact)
    if loc:
        cg = cq * cn - sq * sn
        sg = sq * cn + cq * sn
    return rx, ry, d, qd, cq, sq, ox + qd * cg, oy + qd * sg


@njit(cache=True, inline="always")
def _far(qd, far_length, too_far_length):
    """The server's probability of leaving a field out at sent distance qd."""
    return (qd - far_length) / (too_far_length - far_length)


# ---- the agent's own position from the flags (UT WorldModel::calculateStateAgent) ----
# Sources: tjpalmer/keepaway player/WorldModelUpdate.cc (calculateStateAgent, initParticlesAgent,
# checkParticlesAgent, updateParticlesAgent, resampleParticlesAgent, averageParticles,
# calculateStateAgent2, calculatePosAgentWith2Flags, calculateAngleAgentWithPos,
# getMinMaxDistQuantizeValue, updateAgentAndBallAfterSense), WorldModel.h (iNrParticlesAgent
# 100), SoccerTypes.cc getGlobalPositionFlag (the 55 flags and goals below); rcssserver
# visualsenderplayer.cpp (sendHighFlag: every landmark in the view cone, distance
# Quantize(exp(Quantize(log(d + EPS), quantize_step_l)), 0.1), direction rint to degrees;
# sendLine: inside the pitch one line, the first of l, r, t, b the face ray meets, direction
# rint to degrees from its normal, whose global angle is a multiple of 90 degrees, so the
# UT's neck estimate from the furthest line is the true neck angle rounded to a degree).
N_PARTICLES = 100                  # WorldModel.h iNrParticlesAgent
LOC_PREV = 2 * N_PARTICLES         # wloc row: particle i at [2i], [2i+1]; then prev_vel x, y
LOC_RNG = LOC_PREV + 2             # the agent's drand48 state (an int < 2**48, exact in float64)
LOC_BALL_CHG = LOC_RNG + 1         # cycle of its last see with the ball's change fields (hear.py)
LOC_MSG = LOC_BALL_CHG + 1         # its say message of this cycle (hear.py, MSG_SIZE slots)
MSG_SIZE = 5                       # BallInfo or not (cycleno + 1, 0: none), x, y, vx, vy
# the player's stamina state on the server (stamina.py, ServerParams.stamina; the truth, kept in
# the player's private row beside its say message; not a belief)
LOC_STAMINA = LOC_MSG + MSG_SIZE
LOC_EFFORT = LOC_STAMINA + 1
LOC_RECOVERY = LOC_STAMINA + 2
LOC_CAPACITY = LOC_STAMINA + 3
LOC_SIZE = LOC_STAMINA + 4
QUANTIZE_STEP_L = 0.01             # server quantize_step_l (landmarks)
LOC_ANG_TOL = 1.0                  # checkParticlesAgent: 0.5 deg neck + 0.5 deg flag direction
TAN_LOC_ANG_TOL = math.tan(LOC_ANG_TOL * math.pi / 180.0)
DRAND48_A = 0x5DEECE66D            # drand48: X' = (A X + C) mod 2**48, value X / 2**48
DRAND48_C = 0xB
MASK48 = (1 << 48) - 1
TWO48 = float(1 << 48)
_HL = 52.5                         # half pitch length, half width, margin, penalty area, goal
_HW = 34.0
_MG = 5.0
_PX = _HL - 16.5
_PY = 40.32 / 2.0
_GY = 14.02 / 2.0
FLAGS = np.array(
    [(-_HL, 0.0), (_HL, 0.0)]                                              # g l, g r
    + [(0.0, 0.0), (0.0, -_HW), (0.0, _HW)]                                # f c, f c t, f c b
    + [(-_HL, -_HW), (-_HL, _HW), (_HL, -_HW), (_HL, _HW)]                 # corners
    + [(-_PX, -_PY), (-_PX, 0.0), (-_PX, _PY), (_PX, -_PY), (_PX, 0.0), (_PX, _PY)]
    + [(-_HL, -_GY), (-_HL, _GY), (_HL, -_GY), (_HL, _GY)]                 # f g l/r t/b
    + [(float(x), -_HW - _MG) for x in range(-50, 51, 10)]                 # f t l 50 .. f t r 50
    + [(float(x), _HW + _MG) for x in range(-50, 51, 10)]                  # f b ...
    + [(-_HL - _MG, float(y)) for y in (-30, -20, -10, 0, 10, 20, 30)]     # f l t 30 .. f l b 30
    + [(_HL + _MG, float(y)) for y in (-30, -20, -10, 0, 10, 20, 30)])     # f r ...
N_FLAGS = FLAGS.shape[0]           # 55 (UvA MAX_FLAGS)


@njit(cache=True)
def drand48(wl):
    """The next drand48 value of agent wl's own stream (state in wl[LOC_RNG])."""
    s = np.uint64(wl[LOC_RNG])
    s = (np.uint64(DRAND48_A) * s + np.uint64(DRAND48_C)) & np.uint64(MASK48)
    wl[LOC_RNG] = float(s)
    return float(s) / TWO48


@njit(cache=True)
def init_particles_at(wl, x, y):
    """initParticlesAgent(pos): every particle at (x, y) (the agent knows where it is)."""
    for i in range(N_PARTICLES):
        wl[2 * i] = x
        wl[2 * i + 1] = y
    wl[LOC_PREV] = 0.0
    wl[LOC_PREV + 1] = 0.0


@njit(cache=True)
def move_particles(wl, vx, vy, after_sense):
    """updateParticlesAgent: add (vx, vy) to every particle; after a see (after_sense False)
    first take back what the last call added."""
    px = 0.0 if after_sense else wl[LOC_PREV]
    py = 0.0 if after_sense else wl[LOC_PREV + 1]
    for i in range(N_PARTICLES):
        wl[2 * i] += vx - px
        wl[2 * i + 1] += vy - py
    wl[LOC_PREV] = vx
    wl[LOC_PREV + 1] = vy


@njit(cache=True)
def _inv_q_min(v, q):
    return max(1.0e-10, (np.rint(v / q) - 0.5) * q)


@njit(cache=True)
def _inv_q_max(v, q):
    return (np.rint(v / q) + 0.5) * q


@njit(cache=True)
def minmax_dist(qd, x1):
    """getMinMaxDistQuantizeValue(qd, x1, 0.1): the true distances the server sends as qd."""
    o = qd - 1.0e-10
    lo = 0.0 if o < 0.0 else math.exp(_inv_q_min(math.log(_inv_q_min(o, DIST_ROUND)), x1))
    o += 2.0e-10
    hi = math.exp(_inv_q_max(math.log(_inv_q_max(o, DIST_ROUND)), x1))
    return lo, hi


@njit(cache=True)
def check_particles(wl, count, fqd, fux, fuy, flo, fhi):
    """checkParticlesAgent: keep (in order, at the front) the first count particles within
    every flag's distance range and 1 degree of its perceived global direction (fux, fuy);
    returns how many are left."""
    tol = TAN_LOC_ANG_TOL
    for f in range(N_FLAGS):
        lo2 = flo[f] * flo[f]
        hi2 = fhi[f] * fhi[f]
        fx = FLAGS[f, 0]
        fy = FLAGS[f, 1]
        ux = fux[f]
        uy = fuy[f]
        k = 0
        for i in range(count):
            px = wl[2 * i]
            py = wl[2 * i + 1]
            vx = fx - px
            vy = fy - py
            d2 = vx * vx + vy * vy
            if d2 > lo2 and d2 < hi2:
                c = vx * ux + vy * uy          # |angle to u| <= 1 deg: c > 0, |cross| <= tan c
                s = vy * ux - vx * uy
                if c > 0.0 and abs(s) <= tol * c:
                    wl[2 * k] = px
                    wl[2 * k + 1] = py
                    k += 1
        count = k
        if count == 0:
            break
    return count


@njit(cache=True)
def angle_with_pos(x, y, fdeg):
    """calculateAngleAgentWithPos: the mean (by cos, sin) over the flags of the direction from
    (x, y) to the flag minus its perceived relative direction (radians); cos and sin of each
    difference from the offset and the whole-degree tables (the same values, no atan2)."""
    cx = 0.0
    sx = 0.0
    for f in range(N_FLAGS):
        dx = FLAGS[f, 0] - x
        dy = FLAGS[f, 1] - y
        q = int(fdeg[f]) % 360
        r = math.sqrt(dx * dx + dy * dy)
        if r == 0.0:  # atan2(0, 0) = 0
            cx += COS_DEG[q]
            sx -= SIN_DEG[q]
            continue
        cx += (dx * COS_DEG[q] + dy * SIN_DEG[q]) / r
        sx += (dy * COS_DEG[q] - dx * SIN_DEG[q]) / r
    return math.atan2(sx / N_FLAGS, cx / N_FLAGS)


@njit(cache=True)
def _pos_with_2_flags(f1, f2, fqd, fdeg):
    """calculatePosAgentWith2Flags: (found, x, y) the circles' intersection whose directions
    to the two flags agree best with the perceived ones."""
    ax = FLAGS[f1, 0]
    ay = FLAGS[f1, 1]
    bx = FLAGS[f2, 0]
    by = FLAGS[f2, 1]
    ra = fqd[f1]
    rb = fqd[f2]
    dx = bx - ax
    dy = by - ay
    d = math.sqrt(dx * dx + dy * dy)
    if d == 0.0 or d > ra + rb or d < abs(ra - rb):
        return False, 0.0, 0.0
    a = (ra * ra - rb * rb + d * d) / (2.0 * d)
    h = math.sqrt(max(0.0, ra * ra - a * a))
    mx = ax + a * dx / d
    my = ay + a * dy / d
    x1 = mx + h * dy / d
    y1 = my - h * dx / d
    if h == 0.0:
        return True, x1, y1
    x2 = mx - h * dy / d
    y2 = my + h * dx / d
    # err = |normalize((dir(A - p) - aA) - (dir(B - p) - aB))|, compared through its cosine
    # (err1 < err2 <=> cos1 > cos2): the angle from B - p to A - p by dot and cross, less the
    # whole-degree difference of the perceived directions
    c = int(fdeg[f1] - fdeg[f2]) % 360
    if _pair_cos(ax - x1, ay - y1, bx - x1, by - y1, c) > _pair_cos(ax - x2, ay - y2, bx - x2,
                                                                     by - y2, c):
        return True, x1, y1
    return True, x2, y2


@njit(cache=True)
def _pair_cos(ux, uy, vx, vy, c):
    """cos(dir(u) - dir(v) - c degrees), dir of a zero vector 0 (atan2(0, 0))."""
    n = math.sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy))
    if n == 0.0:
        return math.cos(math.atan2(uy, ux) - math.atan2(vy, vx) - c * DEG)
    return ((vx * ux + vy * uy) * COS_DEG[c] + (vx * uy - vy * ux) * SIN_DEG[c]) / n


@njit(cache=True)
def pos_from_flag_pairs(fqd, fdeg, flo, fhi):
    """calculateStateAgent2's position: the pairwise intersections averaged with weights from
    the uniform variances of the two distance ranges (a running Kalman-style update)."""
    x = 0.0
    y = 0.0
    total = -1.0
    for f1 in range(N_FLAGS):
        for f2 in range(f1 + 1, N_FLAGS):
            ok, px, py = _pos_with_2_flags(f1, f2, fqd, fdeg)
            if not ok:
                continue
            var = ((fhi[f1] - flo[f1]) ** 2 + (fhi[f2] - flo[f2]) ** 2) / 12.0
            if total < 0.0:
                total = var
                x = px
                y = py
            else:
                k = total / (var + total)
                x += k * (px - x)
                y += k * (py - y)
                total -= k * total
    return x, y


@njit(cache=True)
def localise(wl, x0, y0, face, neck_deg, svx, svy, pr):
    """calculateStateAgent after a see of an agent truly at (x0, y0) facing `face`, its neck
    estimated from the line as neck_deg and its sensed velocity (svx, svy) made global with it:
    the particles moved by the velocity / player_decay, filtered by the 55 flags (re-drawn
    around the closest flag if none is left, else every particle at calculateStateAgent2's
    position), their mean, resampled; returns (x, y, neck angle from the flags at that mean)."""
    fqd = np.empty(N_FLAGS)
    fdeg = np.empty(N_FLAGS)
    fux = np.empty(N_FLAGS)
    fuy = np.empty(N_FLAGS)
    flo = np.empty(N_FLAGS)
    fhi = np.empty(N_FLAGS)
    closest = 0
    for f in range(N_FLAGS):
        rx = FLAGS[f, 0] - x0
        ry = FLAGS[f, 1] - y0
        fqd[f] = quant_dist(math.sqrt(rx * rx + ry * ry), QUANTIZE_STEP_L)
        q = int(np.rint(_wrap(math.atan2(ry, rx) - face) / DEG))
        fdeg[f] = q
        g = (q + neck_deg) % 360
        fux[f] = COS_DEG[g]
        fuy[f] = SIN_DEG[g]
        flo[f], fhi[f] = minmax_dist(fqd[f], QUANTIZE_STEP_L)
        if fqd[f] < fqd[closest]:
            closest = f
    move_particles(wl, svx / pr[L.PLAYER_DECAY], svy / pr[L.PLAYER_DECAY], False)
    left = check_particles(wl, N_PARTICLES, fqd, fux, fuy, flo, fhi)
    if left == 0:  # initParticlesAgent(angGlobal) from the closest flag
        back = (fdeg[closest] + 180.0 + neck_deg) * DEG
        for i in range(N_PARTICLES):
            dist = flo[closest] + drand48(wl) * (fhi[closest] - flo[closest])
            ang = norm_angle(back + (-LOC_ANG_TOL + 2.0 * LOC_ANG_TOL * drand48(wl)) * DEG)
            wl[2 * i] = FLAGS[closest, 0] + dist * math.cos(ang)
            wl[2 * i + 1] = FLAGS[closest, 1] + dist * math.sin(ang)
        left = check_particles(wl, N_PARTICLES, fqd, fux, fuy, flo, fhi)
        if left == 0:  # calculateStateAgent2, then initParticlesAgent(pos)
            x, y = pos_from_flag_pairs(fqd, fdeg, flo, fhi)
            px = wl[LOC_PREV]
            py = wl[LOC_PREV + 1]
            init_particles_at(wl, x, y)
            wl[LOC_PREV] = px
            wl[LOC_PREV + 1] = py
            return x, y, angle_with_pos(x, y, fdeg)
    x = 0.0
    y = 0.0
    for i in range(left):
        x += wl[2 * i]
        y += wl[2 * i + 1]
    x /= left
    y /= left
    for i in range(left, N_PARTICLES):  # resampleParticlesAgent
        j = int(drand48(wl) * left)
        wl[2 * i] = wl[2 * j]
        wl[2 * i + 1] = wl[2 * j + 1]
    return x, y, angle_with_pos(x, y, fdeg)


@njit(cache=True)
def see_update(a, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, noise, off, exact):
    """updateAfterSeeMessage of agent a for the true state (pos, vel, body): see the module
    docstring. noise[off + a*(2P-1) ...]: its far-object uniforms (ball, then 2 per player);
    wloc[a]: its localisation particles (KeepawayParams.wm_localisation). Returns True if the
    see gave the ball's change fields (UvA setTimeChangeInformation, read by hear.py)."""
    return see_players(1 << a, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, noise,
                       off, exact) != 0


@njit(cache=True)
def see_players(who, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, noise, off, exact):
    """see_update of every agent a with bit a of ``who`` set (one call per cycle, as
    sense_players); returns the bit mask of those whose see gave the ball's change fields."""
    p = n + m
    ball = p
    chg_mask = 0
    for a in range(p):
        if not (who >> a) & 1:
            continue
        u0 = off + a * (2 * p - 1)
        ba = body[a]
        # own state: neck angle from the line (the true one to a degree), position true or
        # localised from the flags (then the neck angle from the flags too), velocity
        if exact:
            neck = ba
            neck_deg = 0
        else:
            neck_deg = int(np.rint(_wrap(ba) / DEG))
            neck = _wrap(neck_deg * DEG)
        wbody[a, a] = neck
        loc = not exact and pr[L.WM_LOCALISATION] > 0.0
        if loc:
            svx, svy = sensed_velocity(a, pos, vel, body, wbody, exact)
            lx, ly, neck = localise(wloc[a], pos[a, 0], pos[a, 1], ba, neck_deg, svx, svy, pr)
            wpos[a, a, 0] = lx
            wpos[a, a, 1] = ly
            wbody[a, a] = neck
        else:
            wpos[a, a, 0] = pos[a, 0]
            wpos[a, a, 1] = pos[a, 1]
        cn = math.cos(neck)
        sn = math.sin(neck)
        svx, svy = sensed_velocity(a, pos, vel, body, wbody, exact)
        wvel[a, a, 0] = svx
        wvel[a, a, 1] = svy
        wconf[a, a] = 1.0
        own_first = 0 if a < n else n
        own_count = n if a < n else m
        unknown = 0  # bit j: player j seen without a number (mapped below)
        ax = pos[a, 0]
        ay = pos[a, 1]
        k = 0
        for j in range(p):
            if j == a:
                continue
            k += 1
            rx, ry, d, qd, cq, sq, gx, gy = _seen_s(pos[j, 0] - ax, pos[j, 1] - ay, ba, neck,
                                                    neck_deg, exact, loc, cn, sn,
                                                    wpos[a, a, 0], wpos[a, a, 1])
            if not exact and qd > UNUM_FAR_LENGTH:
                if _far(qd, TEAM_FAR_LENGTH, TEAM_TOO_FAR_LENGTH) > noise[u0 + 2 * k - 1]:
                    continue  # not even the team: unusable
                if _far(qd, UNUM_FAR_LENGTH, UNUM_TOO_FAR_LENGTH) > noise[u0 + 2 * k]:
                    unknown |= 1 << j  # no number: mapped below
                    continue
            wpos[a, j, 0] = gx
            wpos[a, j, 1] = gy
            wconf[a, j] = 1.0
            dchg, achg = change_fields(rx, ry, d, qd, vel[j, 0] - vel[a, 0], vel[j, 1] - vel[a, 1],
                                       exact)
            w = achg * DEG * qd
            rvx = dchg * cq - w * sq
            rvy = dchg * sq + w * cq
            vx = svx + rvx * cn - rvy * sn
            vy = svy + rvx * sn + rvy * cn
            s = math.sqrt(vx * vx + vy * vy)
            if s >= (1.0 + pr[L.PLAYER_RAND]) * pr[L.PLAYER_SPEED_MAX]:
                vx *= pr[L.PLAYER_SPEED_MAX] / s
                vy *= pr[L.PLAYER_SPEED_MAX] / s
            wvel[a, j, 0] = vx
            wvel[a, j, 1] = vy
            rb = _wrap(body[j] - ba)
            if exact:
                wbody[a, j] = _wrap(neck + rb)
            elif loc:
                wbody[a, j] = _wrap(neck + int(np.rint(rb / DEG)) * DEG)
            else:
                wbody[a, j] = _wrap((neck_deg + int(np.rint(rb / DEG))) * DEG)
        for j in range(p):  # mapUnknownPlayers: nearest unseen member of that team
            if not (unknown >> j) & 1:
                continue
            # where the see put it (the first loop's values: wpos[a, a] has not changed since)
            ux, uy = _seen_s(pos[j, 0] - ax, pos[j, 1] - ay, ba, neck, neck_deg, exact, loc,
                             cn, sn, wpos[a, a, 0], wpos[a, a, 1])[6:]
            same_team = own_first <= j < own_first + own_count
            first = own_first if same_team else (n if own_first == 0 else 0)
            count = own_count if same_team else (m if own_first == 0 else n)
            target = -1
            best = 1e18
            for q in range(first, first + count):
                if q == a or wconf[a, q] >= 1.0 or wconf[a, q] < PLAYER_CONF_THR:
                    continue
                dq = (wpos[a, q, 0] - ux) ** 2 + (wpos[a, q, 1] - uy) ** 2
                if dq < best:
                    best = dq
                    target = q
            if target >= 0:
                wpos[a, target, 0] = ux
                wpos[a, target, 1] = uy
                wconf[a, target] = 1.0
        # the ball
        rx, ry, d, qd, cq, sq, gx, gy = _seen_s(pos[ball, 0] - ax, pos[ball, 1] - ay, ba, neck,
                                                neck_deg, exact, loc, cn, sn, wpos[a, a, 0],
                                                wpos[a, a, 1])
        wpos[a, ball, 0] = gx
        wpos[a, ball, 1] = gy
        wconf[a, ball] = 1.0
        vx = wvel[a, ball, 0]
        vy = wvel[a, ball, 1]
        chg = exact or _far(qd, UNUM_FAR_LENGTH, UNUM_TOO_FAR_LENGTH) <= noise[u0]
        if chg:
            dchg, achg = change_fields(rx, ry, d, qd, vel[ball, 0] - vel[a, 0],
                                       vel[ball, 1] - vel[a, 1], exact)
            w = achg * DEG * qd
            rvx = dchg * cq - w * sq
            rvy = dchg * sq + w * cq
            cx = svx + rvx * cn - rvy * sn
            cy = svy + rvx * sn + rvy * cn
            tol = 2.0 * pr[L.BALL_RAND] * math.sqrt(vx * vx + vy * vy)
            if abs(cx - vx) <= tol and abs(cy - vy) <= tol:
                cx = 0.5 * (cx + vx)
                cy = 0.5 * (cy + vy)
            vx = cx
            vy = cy
        opp_has = False
        if qd > pr[L.KICKABLE_DIST]:
            first = n if a < n else 0
            count = m if a < n else n
            kd2 = pr[L.KICKABLE_DIST] * pr[L.KICKABLE_DIST]  # referee.kickable, on scalars
            bx = wpos[a, ball, 0]
            by = wpos[a, ball, 1]
            for j in range(first, first + count):
                dx = bx - wpos[a, j, 0]
                dy = by - wpos[a, j, 1]
                if dx * dx + dy * dy <= kd2:
                    opp_has = True
                    break
        s = math.sqrt(vx * vx + vy * vy)
        if opp_has:
            vx = 0.0
            vy = 0.0
        elif s > (1.0 + pr[L.BALL_RAND]) * pr[L.BALL_SPEED_MAX]:
            vx *= pr[L.BALL_SPEED_MAX] / s
            vy *= pr[L.BALL_SPEED_MAX] / s
        wvel[a, ball, 0] = vx
        wvel[a, ball, 1] = vy
        if chg:
            chg_mask |= 1 << a
    return chg_mask


@njit(cache=True)
def forget_all(n, m, wconf):
    """WorldModel::resetEpisode: every player's confidence in the ball and the other players 0
    (time last seen -1); beliefs stay as they were until seen again."""
    p = n + m
    for a in range(p):
        for j in range(p + 1):
            if j != a:
                wconf[a, j] = 0.0


@njit(cache=True)
def _decay_confidence(n, m, wconf):
    p = n + m
    for a in range(p):
        for j in range(p + 1):
            if j != a:
                wconf[a, j] = max(0.0, wconf[a, j] - CONF_DECAY)


# ---- entry points used by cycle.py ----
@njit(cache=True)
def perceive_late(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc,
                  noise, off):
    """Sees of the current state that reach their player after it decided (phase 1, cycle B):
    applied after the commands, before the motion."""
    mode = int(pr[L.PERCEPTION])
    if mode == L.PERCEPTION_FULL:
        return
    t = ist[L.TOTAL_CYCLES]
    late = 0
    for a in range(n + m):
        if sees_late(wphase[a], t):
            late |= 1 << a
    if late != 0:
        chg = see_players(late, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, noise,
                          off, mode == L.PERCEPTION_EXACT)
        for a in range(n + m):
            if (chg >> a) & 1:
                wloc[a, LOC_BALL_CHG] = t


@njit(cache=True)
def perceive(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc, noise,
             off, ctype, carg1, carg2):
    """The messages of a new cycle (after its motion): sense_body for everyone, then the sees
    scheduled now; noise[off ...] holds the see_noise_size far-object uniforms."""
    mode = int(pr[L.PERCEPTION])
    if mode == L.PERCEPTION_FULL:
        copy_truth(pos, vel, body, n, m, wpos, wvel, wbody, wconf)
    else:
        exact = mode == L.PERCEPTION_EXACT
        t = ist[L.TOTAL_CYCLES]
        _decay_confidence(n, m, wconf)
        # each agent's sense_body, then its see if one is scheduled now (sense_players: the
        # agents' updates are independent, so all senses come first, then all sees)
        see = 0
        for a in range(n + m):
            if sees_now(wphase[a], t):
                see |= 1 << a
        every = (1 << (n + m)) - 1
        sense_players(every, every & ~see, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf,
                      wloc, ctype, carg1, carg2, exact)
        chg = see_players(see, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, noise,
                          off, exact)
        for a in range(n + m):
            if (chg >> a) & 1:
                wloc[a, LOC_BALL_CHG] = t
    mark_deciders(ist, wpos, wconf, n, m, pr)


@njit(cache=True)
def perceive_reset(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc,
                   noise, off):
    """World models for an episode's first state. The first episode starts from the truth
    (every localisation particle at the true position: the UT player moved there before the
    kick-off, initParticlesAgent(pos)) and draws each player's see phase (noise[off +
    see_noise_size ...]); later resets are a new cycle of messages without commands: players
    not seeing now keep their stale beliefs (the server moved them: their particles are lost
    at the next see and re-drawn from the flags), with ut_reset_episode at confidence 0."""
    mode = int(pr[L.PERCEPTION])
    p = n + m
    if mode == L.PERCEPTION_FULL or ist[L.EPISODE] == 0:
        copy_truth(pos, vel, body, n, m, wpos, wvel, wbody, wconf)
        if mode != L.PERCEPTION_FULL:
            base = off + p * (2 * p - 1)
            for a in range(p):
                wphase[a] = min(int(noise[base + a] * N_PHASES), N_PHASES - 1)
                init_particles_at(wloc[a], pos[a, 0], pos[a, 1])
                wloc[a, LOC_BALL_CHG] = ist[L.TOTAL_CYCLES]
        mark_deciders(ist, wpos, wconf, n, m, pr)
        return
    if pr[L.UT_RESET_EPISODE] > 0.0:  # the referee's "training": WorldModel::resetEpisode
        forget_all(n, m, wconf)
    no_cmd = np.zeros(p, dtype=np.int64)
    zero = np.zeros(p)
    perceive(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc, noise, off,
             no_cmd, zero, zero)


@njit(cache=True)
def set_world_models(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wloc):
    """After placing a scene by hand (KeepawayGame.set_world): every player has just seen it
    (and knows where it is: its localisation particles at its true position)."""
    copy_truth(pos, vel, body, n, m, wpos, wvel, wbody, wconf)
    for a in range(n + m):
        init_particles_at(wloc[a], pos[a, 0], pos[a, 1])
        wloc[a, LOC_BALL_CHG] = ist[L.TOTAL_CYCLES]
    mark_deciders(ist, wpos, wconf, n, m, pr)
