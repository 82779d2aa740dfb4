"""The server's stamina model (ServerParams.stamina, stamina.py): dash cost, effort, recovery and
capacity against values computed by hand from rcssserver's Player::dash / updateStamina, the
reset restoring it (KeepawayRef::resetField -> recoverAll), and the switch's neutral settings."""

import dataclasses

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim.params import ServerParams, pack_params, physics_preset
from keepaway_sim.perception import (LOC_CAPACITY, LOC_EFFORT, LOC_RECOVERY, LOC_SIZE,
                                     LOC_STAMINA)
from keepaway_sim.physics import CMD_DASH, apply_commands
from keepaway_sim.stamina import dash_stamina, update_stamina

TASK = TaskConfig(3, 2, 20.0, "server19")
S19 = dataclasses.replace(physics_preset("server19"), stamina=True)


def _pr(server=S19):
    return pack_params(TASK, server, KeepawayParams(), noise=False)


def _row(stamina, effort=1.0, recovery=1.0, capacity=130600.0):
    wl = np.zeros(LOC_SIZE)
    wl[LOC_STAMINA], wl[LOC_EFFORT], wl[LOC_RECOVERY], wl[LOC_CAPACITY] = (
        stamina, effort, recovery, capacity)
    return wl


def _state(wl):
    return wl[LOC_STAMINA], wl[LOC_EFFORT], wl[LOC_RECOVERY], wl[LOC_CAPACITY]


def test_presets_carry_the_server_stamina_defaults():
    v9, s19 = physics_preset("v9"), physics_preset("server19")
    assert not v9.stamina and not s19.stamina  # off by default in both
    assert (v9.stamina_max, v9.extra_stamina, v9.stamina_capacity) == (4000.0, 0.0, -1.0)
    assert (s19.stamina_max, s19.extra_stamina, s19.stamina_capacity) == (8000.0, 50.0, 130600.0)
    assert s19.stamina_inc_max == 45.0 and s19.effort_min == 0.6
    with pytest.raises(ValueError, match="stamina_capacity"):
        ServerParams(stamina_capacity=float("nan"))
    with pytest.raises(ValueError, match="stamina_inc_max"):
        ServerParams(stamina_inc_max=-1.0)


def test_a_full_dash_costs_its_power_and_recovery_adds_stamina_inc_max():
    pr = _pr()
    wl = _row(8000.0)
    assert dash_stamina(wl, 100.0, pr) == 100.0
    assert _state(wl) == (7900.0, 1.0, 1.0, 130600.0)
    update_stamina(wl, pr)
    assert _state(wl) == (7945.0, 1.0, 1.0, 130555.0)  # +45, taken from the capacity


def test_a_dash_beyond_the_stamina_uses_extra_stamina_then_effort_and_recovery_fall():
    pr = _pr()
    wl = _row(30.0)
    assert dash_stamina(wl, 100.0, pr) == 80.0  # 30 + extra_stamina 50
    assert wl[LOC_STAMINA] == 0.0
    update_stamina(wl, pr)  # 0 <= 0.3 * 8000: recovery -0.002, effort -0.005
    st, eff, rec, cap = _state(wl)
    assert eff == pytest.approx(0.995) and rec == pytest.approx(0.998)
    assert st == pytest.approx(0.998 * 45.0) and cap == pytest.approx(130600.0 - 0.998 * 45.0)


def test_negative_dashes_cost_double_and_server19_clips_them_to_nothing():
    v9 = _pr(dataclasses.replace(physics_preset("v9"), stamina=True))  # min_dash_power -100
    wl = _row(50.0, capacity=-1.0)
    assert dash_stamina(wl, -40.0, v9) == -25.0  # needs 80, has 50 (v9: no extra stamina)
    assert wl[LOC_STAMINA] == 0.0
    wl = _row(500.0)
    assert dash_stamina(wl, -40.0, _pr()) == 0.0  # server 19: min_dash_power 0
    assert wl[LOC_STAMINA] == 500.0


def test_effort_recovers_above_its_threshold_and_both_stop_at_their_minimum():
    pr = _pr()
    wl = _row(5000.0, effort=0.7, recovery=0.8)  # 5000 >= 0.6 * 8000
    update_stamina(wl, pr)
    assert wl[LOC_EFFORT] == pytest.approx(0.71) and wl[LOC_RECOVERY] == 0.8  # never recovers
    assert wl[LOC_STAMINA] == pytest.approx(5000.0 + 0.8 * 45.0)
    wl = _row(5000.0, effort=0.995)
    update_stamina(wl, pr)
    assert wl[LOC_EFFORT] == 1.0  # capped at effort (effort_max)
    wl = _row(100.0, effort=0.603, recovery=0.501)
    update_stamina(wl, pr)
    assert wl[LOC_EFFORT] == 0.6 and wl[LOC_RECOVERY] == 0.5


def test_the_capacity_limits_recovery_and_v9_has_none():
    pr = _pr()
    wl = _row(7000.0, capacity=10.0)
    update_stamina(wl, pr)
    assert _state(wl) == (7010.0, 1.0, 1.0, 0.0)
    update_stamina(wl, pr)
    assert wl[LOC_STAMINA] == 7010.0
    v9 = _pr(dataclasses.replace(physics_preset("v9"), stamina=True))
    wl = _row(3000.0, capacity=-1.0)
    update_stamina(wl, v9)
    assert _state(wl) == (3045.0, 1.0, 1.0, -1.0)


def test_the_dash_acceleration_scales_with_the_players_effort():
    pr = _pr()
    pos, vel, acc = np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2))
    apply_commands(pos, vel, np.zeros(1), acc, np.array([CMD_DASH]), np.array([100.0]),
                   np.zeros(1), np.zeros(16), 0, 1, pr, -1, np.array([0.8]))
    assert acc[0] == pytest.approx((0.8 * 100.0 * 0.006, 0.0))


def _play(server, cycles, seed=3, perception="full"):
    """Positions of every cycle, and each cycle's (stamina, effort) per player."""
    game = KeepawayGame(TASK, params=server, seed=seed,
                        behaviour=KeepawayParams(perception=perception))
    traj, sta, resets = [], [], []
    for c in range(cycles):
        r = game.step({k: (c // 7) % 3 for k in game.deciding_keepers()})
        traj.append(game.positions().copy())
        sta.append([(game.stamina(j)["stamina"], game.stamina(j)["effort"]) for j in range(5)])
        if r.done:
            game.reset()
            resets.append([game.stamina(j) for j in range(5)])
    return np.array(traj), np.array(sta), resets


@pytest.mark.parametrize("perception", ["full", "server"])
def test_with_keepaways_stamina_inc_max_3500_nothing_changes(perception):
    off, _, _ = _play(physics_preset("server19"), 400, perception=perception)
    on, sta, _ = _play(dataclasses.replace(S19, stamina_inc_max=3500.0), 400,
                       perception=perception)
    assert np.array_equal(off, on)  # recovery refills every dash: effort stays 1
    assert sta[:, :, 0].min() >= 8000.0 - 100.0 and np.all(sta[:, :, 1] == 1.0)


def test_tired_players_move_differently_and_the_reset_restores_them():
    tired = dataclasses.replace(S19, stamina_max=400.0)  # effort falls after a few dashes
    off, _, _ = _play(dataclasses.replace(tired, stamina=False), 600)
    on, sta, resets = _play(tired, 600)
    assert not np.array_equal(off, on)
    assert np.all(np.isfinite(sta))
    assert sta[:, :, 1].min() < 1.0 and sta[:, :, 1].min() >= 0.6
    assert sta[:, :, 0].min() >= 0.0 and sta[:, :, 0].max() <= 400.0
    assert resets, "no episode ended in 600 cycles"
    for r in resets:
        assert all(s == {"stamina": 400.0, "effort": 1.0, "recovery": 1.0,
                         "capacity": 130600.0} for s in r)
