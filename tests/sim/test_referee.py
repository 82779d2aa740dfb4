"""Referee: ball-out and 4-cycle turnover endings as the server's KeepawayRef; reset placement."""

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, KeepawayParams, ServerParams, TaskConfig
from keepaway_sim import layout as L
from keepaway_sim.params import pack_params
from keepaway_sim.referee import referee_check

FAR_KEEPERS = [[8.0, -8.0], [8.0, 8.0], [-8.0, -8.0]]


def quiet_game(task=None, seed=0):
    return KeepawayGame(task or TaskConfig(), seed=seed, noise=False)


def test_ball_leaving_the_region_ends_the_episode():
    game = quiet_game()
    pos = np.array(FAR_KEEPERS + [[-8.0, 8.0], [-8.0, 7.0], [9.5, 0.0]])
    vel = np.zeros_like(pos)
    vel[-1] = (1.0, 0.0)  # next cycle x = 10.5 >= 10
    game.set_world(pos, vel)
    r = game.step({})
    assert r.done and r.end_reason == "ball_out" and r.cycle == 1
    assert game.done and game.end_reason == "ball_out"
    with pytest.raises(RuntimeError, match="reset"):
        game.step({})


def test_ball_inside_does_not_end():
    game = quiet_game()
    pos = np.array(FAR_KEEPERS + [[-8.0, 8.0], [-8.0, 7.0], [9.0, 0.0]])
    vel = np.zeros_like(pos)
    vel[-1] = (0.5, 0.0)
    game.set_world(pos, vel)
    assert not game.step({}).done


def test_taker_controlling_the_ball_four_cycles_ends_the_episode_at_the_next_check():
    game = quiet_game()
    # a taker with the ball at its feet, keepers far away: it holds the ball
    pos = np.array(FAR_KEEPERS + [[0.0, 0.0], [-8.0, 8.0], [0.5, 0.0]])
    game.set_world(pos)
    results = [game.step({}) for _ in range(5)]
    assert [r.done for r in results] == [False, False, False, False, True]
    assert results[-1].end_reason == "taken" and results[-1].cycle == 5


def test_simplified_referee_declares_the_turnover_in_the_same_check():
    game = KeepawayGame(TaskConfig(), seed=0, noise=False,
                        behaviour=KeepawayParams(server_referee=False))
    game.set_world(np.array(FAR_KEEPERS + [[0.0, 0.0], [-8.0, 8.0], [0.5, 0.0]]))
    results = [game.step({}) for _ in range(4)]
    assert [r.done for r in results] == [False, False, False, True]


def _check(ball, take_count, server_referee=True):
    """One KeepawayRef check with keeper 0 at (0, 0), taker 3 at (5, 0), others far away."""
    pr = pack_params(TaskConfig(), None, KeepawayParams(server_referee=server_referee),
                     noise=False)
    pos = np.array(FAR_KEEPERS + [[5.0, 0.0], [-8.0, 8.0], ball], dtype=float)
    pos[0] = (0.0, 0.0)
    ist = np.zeros(L.ist_size(3), dtype=np.int64)
    ist[L.TAKE_COUNT] = take_count
    referee_check(pos, ist, 3, 2, pr)
    return int(ist[L.TAKE_COUNT]), int(ist[L.DONE]), L.END_REASONS[ist[L.END_REASON]]


@pytest.mark.parametrize("ball, before, after", [
    ((2.5, 3.0), 2, 2),   # nobody within kickable distance: unchanged (old rule: reset to 0)
    ((5.5, 0.0), 2, 3),   # a taker alone: one more
    ((0.5, 0.0), 2, 0),   # a keeper alone: reset
])
def test_take_counter_follows_keepaway_ref(ball, before, after):
    assert _check(ball, before) == (after, 0, None)


def test_taker_next_to_a_keeper_still_counts():
    pr = pack_params(TaskConfig(), noise=False)
    pos = np.array(FAR_KEEPERS + [[1.0, 0.0], [-8.0, 8.0], [0.5, 0.0]])
    pos[0] = (0.0, 0.0)
    ist = np.zeros(L.ist_size(3), dtype=np.int64)
    ist[L.TAKE_COUNT] = 1
    referee_check(pos, ist, 3, 2, pr)
    assert ist[L.TAKE_COUNT] == 2 and ist[L.DONE] == 0


def test_old_rule_resets_when_nobody_has_the_ball():
    assert _check((2.5, 3.0), 2, server_referee=False) == (0, 0, None)


def test_reached_count_ends_at_the_next_check_and_ball_out_comes_first():
    # the count reached 4 at the previous check: this check ends the episode, ...
    assert _check((2.5, 3.0), 4) == (4, 1, "taken")
    # ... unless the ball left the region in between: then it is "ball_out"
    assert _check((10.0, 3.0), 4) == (4, 1, "ball_out")
    # a count of 3 that grows to 4 does not end it yet
    assert _check((5.5, 0.0), 3) == (4, 0, None)


def test_taker_control_must_be_consecutive():
    game = quiet_game()
    pos = np.array(FAR_KEEPERS + [[0.0, 0.0], [-8.0, 8.0], [0.5, 0.0]])
    game.set_world(pos)
    game.step({})
    game.step({})
    # the ball is knocked away from the taker: the count restarts
    pos = game.positions()
    pos[-1] = pos[3] + (3.0, 0.0)
    vel = np.zeros_like(pos)
    game.set_world(pos, vel)
    r = game.step({})
    assert not r.done


def _slots(keepers, half):
    """Slot of each keeper: 0, 1, 2 = the corner it starts in, 3 = the centre."""
    corners = np.array([[-1, -1], [1, -1], [1, 1]]) * half
    out = []
    for k in keepers:
        inside = np.all(np.abs(corners - k) <= 3.0 + 1e-12, axis=1)
        if inside.any():
            assert inside.sum() == 1, k
            out.append(int(np.argmax(inside)))
        else:
            assert np.all(np.abs(k) <= 1.0), k
            out.append(3)
    return tuple(out)


@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3), TaskConfig(5, 4, 25.0)])
def test_reset_placement_rotates_over_all_keepers(task):
    half = task.region_size_m / 2
    game = KeepawayGame(task, seed=11)
    n = task.n_keepers
    seen = set()
    for _ in range(80):
        snap = game.snapshot()
        k, t, b = snap["keepers"], snap["takers"], snap["ball"]
        assert snap["cycle"] == 0 and not snap["done"]
        assert tuple(b) == pytest.approx((-half + 4.0, -half + 4.0))
        slots = _slots(k, half)
        assert sorted(slots) == [0, 1, 2] + [3] * (n - 3)
        # keeper i takes slot (r + i) mod n: consecutive keepers follow each other
        seq = [(slots.index(0) + i) % n for i in range(3)]
        assert [slots[j] for j in seq] == [0, 1, 2]
        seen.add(slots)
        assert np.all(t[:, 0] >= -half) and np.all(t[:, 0] <= -half + 3.0)
        assert np.all(t[:, 1] <= half) and np.all(t[:, 1] >= half - 3.0)
        assert np.all(snap["keeper_vel"] == 0) and np.all(snap["ball_vel"] == 0)
        game.reset()
    assert len(seen) == n  # rotated over all n keepers (old rule: over 3, keeper 4+ central)
    if n > 3:
        central = {i for s in seen for i in range(n) if s[i] == 3}
        assert central == set(range(n))  # any keeper may start central


def test_simplified_reset_keeps_extra_keepers_central():
    game = KeepawayGame(TaskConfig(4, 3), seed=11, behaviour=KeepawayParams(server_referee=False))
    for _ in range(30):
        assert _slots(game.snapshot()["keepers"], 10.0)[3] == 3
        game.reset()


def test_collisions_can_be_switched_off():
    task = TaskConfig()
    on = KeepawayGame(task, seed=2, noise=False)
    off = KeepawayGame(task, ServerParams(collisions=False), seed=2, noise=False)
    pos = np.array([[0.0, 0.0], [0.2, 0.0], [8.0, 8.0], [-8.0, 8.0], [-8.0, 7.0], [5.0, 5.0]])
    for g in (on, off):
        g.set_world(pos)
    d_on = np.hypot(*(on.positions()[1] - on.positions()[0]))
    on.step({})
    off.step({})
    p_on, p_off = on.positions(), off.positions()
    assert d_on < 0.6
    assert np.hypot(*(p_on[1] - p_on[0])) >= 0.6 - 1e-9
    assert np.hypot(*(p_off[1] - p_off[0])) < 0.6
