"""One 100 ms cycle of a whole game as a single kernel: behaviour -> motion -> referee -> senses.

``step_world`` is the only function that advances a world; KeepawayGame calls it once per cycle
and the batched runners call it in a loop over games, so both share every rule. Behaviour reads
each player's world model (wpos, wvel, wbody, wconf; perception.py), physics and referee the
truth; the cycle ends with the players' senses, so the world models (and the state vectors a
learner reads from them) are those of the next cycle's decisions.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.behaviour import keeper_commands, taker_commands
from keepaway_sim.hear import hear_messages, say_messages
from keepaway_sim.perception import (LOC_SIZE, mark_deciders, perceive, perceive_late,
                                     perceive_reset)
from keepaway_sim.physics import apply_commands, move_all, resolve_collisions
from keepaway_sim.referee import referee_check, reset_world, update_control
from keepaway_sim.stamina import recover_all, stamina_commands, update_stamina_all


@njit(cache=True)
def make_scratch(n, m):
    """Per-cycle work arrays: accelerations (P+1, 2) and the command type/args (P,)."""
    p = n + m
    return (np.zeros((p + 1, 2)), np.zeros(p, dtype=np.int64), np.zeros(p), np.zeros(p))


@njit(cache=True)
def packed_sizes(n, m):
    """Lengths (float64, int64) of one game's arrays packed in two buffers (unpack_world)."""
    p = n + m
    return (4 * (p + 1) + p + 4 * p * (p + 1) + p * p + p * (p + 1) + 2 * (p + 1) + 2 * p
            + p * LOC_SIZE, L.LAST_DEC + 2 * n + n + 2 * p)


@njit(cache=True)
def unpack_world(fw, iw, n, m):
    """Views of one game packed in fw (float64) and iw (int64), sizes from packed_sizes: (pos,
    vel, body, wpos, wvel, wbody, wconf, acc, carg1, carg2, ist, actions, wphase, ctype, wloc),
    so a cycle needs a kernel call with few arguments (step_packed)."""
    p = n + m
    a = 0
    pos = fw[a:a + 2 * (p + 1)].reshape((p + 1, 2))
    a += 2 * (p + 1)
    vel = fw[a:a + 2 * (p + 1)].reshape((p + 1, 2))
    a += 2 * (p + 1)
    body = fw[a:a + p]
    a += p
    wpos = fw[a:a + 2 * p * (p + 1)].reshape((p, p + 1, 2))
    a += 2 * p * (p + 1)
    wvel = fw[a:a + 2 * p * (p + 1)].reshape((p, p + 1, 2))
    a += 2 * p * (p + 1)
    wbody = fw[a:a + p * p].reshape((p, p))
    a += p * p
    wconf = fw[a:a + p * (p + 1)].reshape((p, p + 1))
    a += p * (p + 1)
    acc = fw[a:a + 2 * (p + 1)].reshape((p + 1, 2))
    a += 2 * (p + 1)
    carg1 = fw[a:a + p]
    carg2 = fw[a + p:a + 2 * p]
    a += 2 * p
    wloc = fw[a:a + p * LOC_SIZE].reshape((p, LOC_SIZE))
    k = L.LAST_DEC + 2 * n  # layout.ist_size
    return (pos, vel, body, wpos, wvel, wbody, wconf, acc, carg1, carg2, iw[:k], iw[k:k + n],
            iw[k + n:k + n + p], iw[k + n + p:k + n + 2 * p], wloc)


@njit(cache=True)
def step_packed(fw, iw, noise, off, n, m, pr):
    """step_world on a packed game (unpack_world); returns the keepers deciding next as a bit
    mask (bit i: keeper i) and whether the episode ended."""
    (pos, vel, body, wpos, wvel, wbody, wconf, acc, carg1, carg2, ist, actions, wphase,
     ctype, wloc) = unpack_world(fw, iw, n, m)
    step_world(pos, vel, body, ist, actions, noise, off, n, m, pr, acc, ctype, carg1, carg2,
               wpos, wvel, wbody, wconf, wphase, wloc)
    mask = 0
    for i in range(n):
        if ist[L.LAST_DEC + n + i] == 1:
            mask |= 1 << i
    return mask, ist[L.DONE] == 1


@njit(cache=True)
def reset_game(pos, vel, body, ist, noise, off, n, m, pr, wpos, wvel, wbody, wconf, wphase,
               wloc):
    """Place a new episode and update the world models (noise[off : off + the reset size of
    layout.game_noise_sizes])."""
    reset_world(pos, vel, body, ist, noise, off, n, m, pr)
    if pr[L.STAMINA] > 0.0:  # KeepawayRef::resetField -> Stadium::recoveryPlayers
        recover_all(wloc, n + m, pr)
    perceive_reset(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc,
                   noise, off + int(pr[L.RESET_SEE_NOISE_OFF]))


@njit(cache=True)
def int_command_args(carg1, carg2, sent1, sent2):
    """The arguments as the UT players send them (KeepawayParams.ut_int_commands): each one
    truncated towards zero, as SoccerCommand's "%d" of an (int) cast."""
    for i in range(carg1.shape[0]):
        sent1[i] = float(int(carg1[i]))
        sent2[i] = float(int(carg2[i]))


@njit(cache=True)
def step_world(pos, vel, body, ist, actions, noise, off, n, m, pr, acc, ctype, carg1, carg2,
               wpos, wvel, wbody, wconf, wphase, wloc):
    """Advance one cycle with noise[off : off + the cycle size of layout.game_noise_sizes];
    no-op once the episode ended."""
    if ist[L.DONE] == 1:
        return
    p = n + m
    for i in range(p):
        ctype[i] = 0
        carg1[i] = 0.0
        carg2[i] = 0.0
    keeper_commands(wpos, wvel, wbody, wconf, ist, actions, n, m, pr, ctype, carg1, carg2)
    taker_commands(wpos, wvel, wbody, wconf, n, m, pr, ctype, carg1, carg2)
    # KeepawayParams.ut_say_hear: each player's message, made from its world model as it decided
    say_hear = pr[L.UT_SAY_HEAR] > 0.0 and int(pr[L.PERCEPTION]) != L.PERCEPTION_FULL
    if say_hear:
        say_messages(wpos, wvel, wbody, wconf, wloc, ist[L.TOTAL_CYCLES], n, m, pr, ctype,
                     carg1, carg2)
    see_off = off + int(pr[L.SEE_NOISE_OFF])
    perceive_late(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc, noise,
                  see_off)
    stamina = pr[L.STAMINA] > 0.0
    if pr[L.UT_INT_COMMANDS] > 0.0 or stamina:
        sent1 = np.empty(p)
        sent2 = np.empty(p)
        if pr[L.UT_INT_COMMANDS] > 0.0:
            # KeepawayParams.ut_int_commands: the server executes the whole numbers sent
            int_command_args(carg1, carg2, sent1, sent2)
        else:
            sent1[:] = carg1
            sent2[:] = carg2
        if stamina:
            # ServerParams.stamina: each dash limited by the stamina left, scaled by the effort
            effort = np.empty(p)
            stamina_commands(ctype, sent1, wloc, effort, p, pr)
            apply_commands(pos, vel, body, acc, ctype, sent1, sent2, noise, off, p, pr,
                           off + 2 + 3 * p + n, effort)
        else:
            apply_commands(pos, vel, body, acc, ctype, sent1, sent2, noise, off, p, pr,
                           off + 2 + 3 * p + n)
    else:
        apply_commands(pos, vel, body, acc, ctype, carg1, carg2, noise, off, p, pr,
                       off + 2 + 3 * p + n)  # = layout.kick_noise_offset(n, m)
    move_all(pos, vel, acc, noise, off, p, pr)
    if pr[L.COLLISIONS] > 0.0:
        resolve_collisions(pos, vel, p, pr)
    ist[L.CYCLE] += 1
    ist[L.TOTAL_CYCLES] += 1
    referee_check(pos, ist, n, m, pr)
    update_control(pos, ist, n, m, pr)
    if stamina:  # Stadium::step: updateStamina after the referees
        update_stamina_all(wloc, p, pr)
    perceive(pos, vel, body, ist, n, m, pr, wpos, wvel, wbody, wconf, wphase, wloc, noise,
             see_off, ctype, carg1, carg2)
    if say_hear:  # heard in the next cycle, after its sense / see updates (updateAll)
        hear_messages(wpos, wvel, wconf, wloc, ist[L.TOTAL_CYCLES], n, m)
        mark_deciders(ist, wpos, wconf, n, m, pr)
