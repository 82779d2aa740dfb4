"""The soccer server's stamina model (ServerParams.stamina): dash cost, effort, recovery, capacity.

Sources: rcssserver src/player.cpp (Player::dash, updateStamina, recoverAll,
recoverStaminaCapacity), src/stadium.cpp (Stadium::step: the commands, then the motion, the
referees, then updateStamina for every player; recoveryPlayers), src/referee.cpp
(KeepawayRef::resetField calls recoveryPlayers at every reset), src/heteroplayer.cpp (the default
player type: stamina_inc_max, extra_stamina, effort_max = effort_init, effort_min), src/
serverparam.cpp (the defaults). Each player's state is four slots of its ``wloc`` row
(perception.LOC_STAMINA ...): stamina, effort, recovery, remaining capacity.
"""

from __future__ import annotations

from numba import njit

from keepaway_sim import layout as L
from keepaway_sim.perception import LOC_CAPACITY, LOC_EFFORT, LOC_RECOVERY, LOC_STAMINA
from keepaway_sim.physics import CMD_DASH


@njit(cache=True)
def recover_all(wloc, n_players, pr):
    """Player::recoverAll for every player: full stamina, recovery 1, effort max, capacity."""
    for a in range(n_players):
        wloc[a, LOC_STAMINA] = pr[L.STAMINA_MAX]
        wloc[a, LOC_EFFORT] = pr[L.EFFORT]
        wloc[a, LOC_RECOVERY] = 1.0
        wloc[a, LOC_CAPACITY] = pr[L.STAMINA_CAPACITY]


@njit(cache=True)
def dash_stamina(wl, power, pr):
    """Player::dash's stamina part for one player's row ``wl``: the power clipped to the dash
    range, its cost (twice |power| backwards) limited to stamina + extra_stamina and taken from
    the stamina (not below 0); returns the power the stamina allows."""
    lo = pr[L.MIN_DASH_POWER]
    hi = pr[L.MAX_DASH_POWER]
    power = lo if power < lo else (hi if power > hi else power)
    back = power < 0.0
    need = power * -2.0 if back else power
    need = min(need, wl[LOC_STAMINA] + pr[L.EXTRA_STAMINA])
    wl[LOC_STAMINA] = max(0.0, wl[LOC_STAMINA] - need)
    return need / -2.0 if back else need


@njit(cache=True)
def update_stamina(wl, pr):
    """Player::updateStamina for one player's row ``wl`` (once per cycle, after the motion):
    recovery and effort fall below their thresholds, effort rises above effort_inc_thr, then
    stamina regains recovery * stamina_inc_max, within stamina_max and the capacity left."""
    smax = pr[L.STAMINA_MAX]
    st = wl[LOC_STAMINA]
    if st <= pr[L.RECOVER_DEC_THR] * smax:
        if wl[LOC_RECOVERY] > pr[L.RECOVER_MIN]:
            wl[LOC_RECOVERY] -= pr[L.RECOVER_DEC]
        if wl[LOC_RECOVERY] < pr[L.RECOVER_MIN]:
            wl[LOC_RECOVERY] = pr[L.RECOVER_MIN]
    if st <= pr[L.EFFORT_DEC_THR] * smax:
        if wl[LOC_EFFORT] > pr[L.EFFORT_MIN]:
            wl[LOC_EFFORT] -= pr[L.EFFORT_DEC]
        if wl[LOC_EFFORT] < pr[L.EFFORT_MIN]:
            wl[LOC_EFFORT] = pr[L.EFFORT_MIN]
    if st >= pr[L.EFFORT_INC_THR] * smax:
        if wl[LOC_EFFORT] < pr[L.EFFORT]:
            wl[LOC_EFFORT] += pr[L.EFFORT_INC]
            if wl[LOC_EFFORT] > pr[L.EFFORT]:
                wl[LOC_EFFORT] = pr[L.EFFORT]
    inc = min(wl[LOC_RECOVERY] * pr[L.STAMINA_INC_MAX], smax - st)
    cap = pr[L.STAMINA_CAPACITY] >= 0.0
    if cap and inc > wl[LOC_CAPACITY]:
        inc = wl[LOC_CAPACITY]
    st += inc
    wl[LOC_STAMINA] = smax if st > smax else st
    if cap:
        wl[LOC_CAPACITY] = max(0.0, wl[LOC_CAPACITY] - inc)


@njit(cache=True)
def stamina_commands(ctype, sent1, wloc, effort, n_players, pr):
    """Every dashing player's dash through dash_stamina (sent1[i] becomes the power its stamina
    allows); effort[i] is the effort its dash is executed with."""
    for i in range(n_players):
        effort[i] = wloc[i, LOC_EFFORT]
        if ctype[i] == CMD_DASH:
            sent1[i] = dash_stamina(wloc[i], sent1[i], pr)


@njit(cache=True)
def update_stamina_all(wloc, n_players, pr):
    """update_stamina for every player (Stadium::step, after the referees)."""
    for a in range(n_players):
        update_stamina(wloc[a], pr)
