"""The UT Keepaway players' say / hear messages (KeepawayParams.ut_say_hear): the ball's BallInfo.

Sources (read through the project's search tool), once for this module:
- tjpalmer/keepaway player/KeepawayPlayer.cc: mainLoop sends, with every cycle's commands
  (cycle > 0, every hear_decay = 1 cycles: shallISaySomething), makeSayMessage(soc): a BallInfo
  if the ball's information is good (change fields seen now within 20 m, or seen now within
  visible_distance 3 m, or kickable while predictBallInfoAfterCommand puts it beyond the
  kickable distance of predictAgentPosAfterCommand); a kickable ball is sent as the agent's own
  prediction after its kick (cycleno 0) if that leaves kickable distance + 0.2 of
  predictAgentPos(1, 0), else at its believed position with zero velocity (cycleno 1);
  otherwise the believed ball (cycleno 1). Then OppPos of the closest opponent seen now within
  3 m and OurPos (not modelled: below).
- player/SayMsgDataTypes.h, SayMsgTypes.h: each value is one of 73 characters, the floor of
  (x + 53) / 106 * 73, (y + 34) / 68 * 73, (v + 2.7) / 5.4 * 73 (clamped to 0..72; x, y in
  float, the velocities in double), decoded as i / 73 * span - offset: 1.45 m, 0.93 m and
  0.074 m/cycle steps, always rounded down.
- rcssserver src/audio.cpp AudioSenderPlayerv8 (protocol 8+): the messages said in a cycle are
  sent at the next cycle's start (newCycle), in random order (irand); a listener hears in full
  as many teammate messages as its hear capacity allows (serverparam.cpp hear_max 1, hear_inc 1,
  hear_decay 1, the same in v9 and 19; audio_cut_dist 50 m reaches the whole region), the rest
  as "(hear t our unum)", which the UT SenseHandler::analyzeHearMessage ignores ('o'), as it
  does its own ("self") and opponents' messages. So each player hears one teammate's message,
  uniformly at random (drawn here from the hearer's own drand48 stream,
  perception.drand48: nothing else moves when the switch is off), in the cycle after it was said.
- player/WorldModelUpdate.cc: updateAll processes the stored message after the sense / see
  updates, before the decision (processPlayerMessage); WorldModelSayMsgTypes.cc WMBallInfo::process
  rolls the ball cycleno cycles (decay 0.94) and applies it if the ball's change information is
  older than 3 cycles and it is beyond 3 m, or older than cycleno cycles with a velocity more
  than 0.3 off and beyond 3 m; processPerfectHearInfoBall then sets it when the ball's
  confidence is below 1 - (cycleno + 1) / 100 or the velocity is more than 0.3 off, with that
  confidence (getTimeFromConfidence).
Not modelled: OurPos does nothing in the UT code (processPlayerMessage decodes with the
hearer's own number as the sender, so WMOurPos::process updates the agent itself, which
processPerfectHearInfo refuses), but it is added whenever the speaker's own confidence is above
player_high_conf_thr 0.92 (always, with a see every cycle or two), so every teammate says
something each cycle (ActHandler::sendCommands drops only an empty string) and the one heard is
uniform over all teammates, a message without BallInfo included, as hear_messages draws; OppPos
(confidence 0.98) replaces only a belief not seen for 2 cycles, which with unrestricted vision
happens only for players beyond 20 m whose number the see left out; messages said in an
episode's last cycle reach the state before the reset.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.perception import CONF_DECAY, LOC_BALL_CHG, LOC_MSG, drand48
from keepaway_sim.physics import CMD_DASH, CMD_KICK, CMD_NONE, kick_accel
from keepaway_sim.skills import ut_dash_state

VISIBLE_DISTANCE = 3.0       # ServerParam visible_distance (makeSayMessage, WMBallInfo)
GOOD_BALL_DIST = 20.0        # makeSayMessage: change information within this distance
PASS_GAP = 0.2               # makeSayMessage: a kick is a pass beyond kickable distance + this
HEAR_BALL_DECAY = 0.94       # WMBallInfo::process rolls the ball with this literal
HEAR_VEL_DIFF = 0.3          # WMBallInfo / processPerfectHearInfoBall: velocity difference
HEAR_OLD = 3                 # WMBallInfo: change information older than this many cycles
NUMCHARS = 73                # SayMsgDataTypes.h: the characters a value is encoded with
_F53 = np.float32(53.0)
_F106 = np.float32(106.0)
_F34 = np.float32(34.0)
_F68 = np.float32(68.0)
_F73 = np.float32(73.0)


@njit(cache=True)
def _index(q):
    """get_printable_char's index: (int) of the float value, clamped to the 73 characters."""
    i = int(np.float32(q))
    return min(max(i, 0), NUMCHARS - 1)


@njit(cache=True)
def encode_x(x):
    """DataTypes::X round trip: the decoded value of x (float arithmetic, floor to 1.45 m)."""
    i = _index(np.float32(np.float32(x) + _F53) / _F106 * _F73)
    return float(np.float32(float(np.float32(i) / _F73) * 106.0 - 53.0))


@njit(cache=True)
def encode_y(y):
    """DataTypes::Y round trip (floor to 0.93 m)."""
    i = _index(np.float32(np.float32(y) + _F34) / _F68 * _F73)
    return float(np.float32(float(np.float32(i) / _F73) * 68.0 - 34.0))


@njit(cache=True)
def encode_v(v):
    """DataTypes::dX / dY round trip (double arithmetic, floor to 0.074 m/cycle)."""
    i = _index((float(np.float32(v)) + 2.7) / 5.4 * NUMCHARS)
    return float(np.float32(float(np.float32(i) / _F73) * 5.4 - 2.7))


@njit(cache=True)
def ball_after_own_command(a, wp, wv, body, ctype, carg1, carg2, pr):
    """predictBallInfoAfterCommand in a's world model: (x, y, vx, vy) of the ball next cycle,
    with its own kick (as perception.sense_update predicts it)."""
    ball = wp.shape[0] - 1
    bvx = wv[ball, 0]
    bvy = wv[ball, 1]
    if ctype[a] == CMD_KICK:
        power = carg1[a]
        kdir = carg2[a]
        if pr[L.UT_INT_COMMANDS] > 0.0:  # the (int) casts
            power = float(int(power))
            kdir = float(int(kdir))
        ax, ay = kick_accel(wp[a, 0], wp[a, 1], body, wp[ball, 0], wp[ball, 1], power, kdir, pr)
        bvx += ax
        bvy += ay
        s = math.sqrt(bvx * bvx + bvy * bvy)
        if s > pr[L.BALL_SPEED_MAX]:
            bvx *= pr[L.BALL_SPEED_MAX] / s
            bvy *= pr[L.BALL_SPEED_MAX] / s
    return (wp[ball, 0] + bvx, wp[ball, 1] + bvy, bvx * pr[L.BALL_DECAY],
            bvy * pr[L.BALL_DECAY])


@njit(cache=True)
def say_messages(wpos, wvel, wbody, wconf, wloc, t, n, m, pr, ctype, carg1, carg2):
    """makeSayMessage's BallInfo of every player after deciding in cycle t, as its hearers
    decode it: wloc[a, LOC_MSG ...] = (cycleno + 1 or 0 for none, x, y, vx, vy)."""
    p = n + m
    ball = p
    kd = pr[L.KICKABLE_DIST]
    for a in range(p):
        wl = wloc[a]
        wl[LOC_MSG] = 0.0
        if t <= 0:
            continue
        wp = wpos[a]
        wv = wvel[a]
        body = wbody[a, a]
        rel = math.sqrt((wp[ball, 0] - wp[a, 0]) ** 2 + (wp[ball, 1] - wp[a, 1]) ** 2)
        seen = wconf[a, ball] >= 1.0
        px, py, pvx, pvy = ball_after_own_command(a, wp, wv, body, ctype, carg1, carg2, pr)
        # predictAgentPosAfterCommand: a dash as sent, a turn / kick as dash 0, none as 0.01
        power = carg1[a] if ctype[a] == CMD_DASH else (0.01 if ctype[a] == CMD_NONE else 0.0)
        ax, ay, _, _ = ut_dash_state(power, wp[a, 0], wp[a, 1], wv[a, 0], wv[a, 1], body, pr)
        good = ((wl[LOC_BALL_CHG] == t and rel < GOOD_BALL_DIST and seen)
                or (rel < VISIBLE_DISTANCE and seen)
                or (rel < kd and math.sqrt((px - ax) ** 2 + (py - ay) ** 2) > kd))
        if not good:
            continue
        bx = wp[ball, 0]
        by = wp[ball, 1]
        bvx = wv[ball, 0]
        bvy = wv[ball, 1]
        diff = 0
        if rel < kd:
            if ctype[a] == CMD_KICK:
                bx, by, bvx, bvy = px, py, pvx, pvy
                qx, qy, _, _ = ut_dash_state(0.0, wp[a, 0], wp[a, 1], wv[a, 0], wv[a, 1], body,
                                             pr)  # predictAgentPos(1, 0)
                if math.sqrt((bx - qx) ** 2 + (by - qy) ** 2) > kd + PASS_GAP:
                    diff = 1
            if diff == 0:
                bx = wp[ball, 0]
                by = wp[ball, 1]
                bvx = 0.0
                bvy = 0.0
        wl[LOC_MSG] = float(2 - diff)  # cycleno + 1
        wl[LOC_MSG + 1] = encode_x(bx)
        wl[LOC_MSG + 2] = encode_y(by)
        wl[LOC_MSG + 3] = encode_v(bvx)
        wl[LOC_MSG + 4] = encode_v(bvy)


@njit(cache=True)
def hear_ball(h, wpos, wvel, wconf, wloc, t, cycleno, x, y, vx, vy):
    """WMBallInfo::process of player h in cycle t (after its sense / see updates) for a heard
    ball (x, y, vx, vy) said cycleno cycles ahead of t; True if h's ball belief was replaced."""
    for _ in range(cycleno):
        x += vx
        y += vy
        vx *= HEAR_BALL_DECAY
        vy *= HEAR_BALL_DECAY
    ball = wpos.shape[1] - 1
    wp = wpos[h]
    wv = wvel[h]
    chg = wloc[h, LOC_BALL_CHG]
    rel = math.sqrt((wp[ball, 0] - wp[h, 0]) ** 2 + (wp[ball, 1] - wp[h, 1]) ** 2)
    dv = math.sqrt((vx - wv[ball, 0]) ** 2 + (vy - wv[ball, 1]) ** 2)
    if not ((chg < t - HEAR_OLD and rel > VISIBLE_DISTANCE)
            or (chg < t - cycleno and dv > HEAR_VEL_DIFF and rel > VISIBLE_DISTANCE)):
        return False
    # processPerfectHearInfoBall with confidence 1 - (cycleno + 1) / 100
    age = int(np.rint((1.0 - wconf[h, ball]) / CONF_DECAY))
    if not (age > cycleno + 1 or dv > HEAR_VEL_DIFF):
        return False
    wp[ball, 0] = x
    wp[ball, 1] = y
    wv[ball, 0] = vx
    wv[ball, 1] = vy
    wconf[h, ball] = 1.0 - CONF_DECAY * (cycleno + 1)
    return True


@njit(cache=True)
def hear_messages(wpos, wvel, wconf, wloc, t, n, m):
    """Every player hears one teammate's message of the cycle before (uniformly at random from
    its own drand48 stream when several spoke) and processes its BallInfo (hear_ball)."""
    p = n + m
    for h in range(p):
        first = 0 if h < n else n
        count = n if h < n else m
        if count < 2:
            continue
        k = 0
        if count > 2:
            k = int(drand48(wloc[h]) * (count - 1))
        j = first + k
        if j >= h:
            j += 1
        msg = wloc[j]
        if msg[LOC_MSG] > 0.0:
            hear_ball(h, wpos, wvel, wconf, wloc, t, int(msg[LOC_MSG]) - 1, msg[LOC_MSG + 1],
                      msg[LOC_MSG + 2], msg[LOC_MSG + 3], msg[LOC_MSG + 4])
