"""KeepawayGame per-cycle contract: deciders, rewards, results, counters, snapshots, seeds."""

import numpy as np
import pytest

from keepaway_sim import KeepawayGame, StepResult, TaskConfig, make_policy


def play_episode(game, policy=None, max_cycles=5000):
    """Play to the end; return [(cycle, deciders, actions)] and the last StepResult."""
    log = []
    r = None
    while not game.done and game.cycle < max_cycles:
        dec = game.deciding_keepers()
        acts = {k: policy(game.state(k)) for k in dec} if policy else {}
        log.append((game.cycle, tuple(dec), tuple(sorted(acts.items()))))
        r = game.step(acts)
    return log, r


def test_first_cycles_and_result_fields():
    game = KeepawayGame(TaskConfig(), seed=0)
    assert game.episode == 0 and game.cycle == 0 and game.total_cycles == 0
    r = game.step({})
    assert isinstance(r, StepResult)
    assert r.cycle == 1 and game.cycle == 1 and game.total_cycles == 1
    assert r.done is False and r.end_reason is None


def test_due_keeper_without_action_is_defaulted_to_hold():
    game = KeepawayGame(TaskConfig(), seed=0)
    while not game.deciding_keepers():
        game.step({})
    due = game.deciding_keepers()
    r = game.step({})
    assert r.defaulted == tuple(due)
    assert all(game.has_decided(k) for k in due)


def test_actions_of_keepers_that_are_not_due_are_ignored():
    game = KeepawayGame(TaskConfig(), seed=0)
    assert game.deciding_keepers() == []
    r = game.step({0: 2, 1: 1, 2: 1})
    assert r.defaulted == () and not any(game.has_decided(k) for k in range(3))


def test_reward_counts_cycles_between_a_keepers_decisions_and_to_the_end():
    game = KeepawayGame(TaskConfig(), seed=3)
    pol = make_policy("hand_coded", game.task)
    last = {}
    checked = 0
    for _ in range(5):
        while not game.done:
            for k in game.deciding_keepers():
                expected = game.cycle - last[k] if k in last else 0
                assert game.reward_since_decision(k) == expected
                last[k] = game.cycle
                checked += 1
            game.step({k: pol(game.state(k)) for k in game.deciding_keepers()})
        for k in range(3):
            expected = game.cycle - last[k] if k in last else 0
            assert game.reward_since_decision(k) == expected  # the final reward
        game.reset()
        last.clear()
        assert all(game.reward_since_decision(k) == 0 for k in range(3))
    assert checked > 20


@pytest.mark.parametrize("ut", [True, False])
def test_a_pass_is_followed_through_without_new_decisions(ut):
    from keepaway_sim.params import KeepawayParams, simple_skills

    behaviour = KeepawayParams() if ut else simple_skills()
    game = KeepawayGame(TaskConfig(), seed=0, noise=False, behaviour=behaviour)
    pos = np.array([[0.0, 0.0], [-7.0, 0.0], [0.0, 5.0], [9.0, -9.0], [8.5, -9.0],
                    [0.5, 0.0]])
    game.set_world(pos)
    game.step({0: 1})
    # UT (KeepawayPlayer): the pass is repeated only while the passer still has the ball; here
    # one kick sends it away. Simplified: followed through until another player can kick.
    assert game.snapshot()["passer"] == (-1 if ut else 0)
    for _ in range(30):
        assert 0 not in game.deciding_keepers()
        if game.deciding_keepers():
            break
        game.step({})
    assert game.deciding_keepers() == [2]
    assert game.snapshot()["passer"] == -1


def test_reset_starts_the_next_episode():
    game = KeepawayGame(TaskConfig(), seed=1)
    _, r = play_episode(game)
    assert r.done and r.end_reason in ("ball_out", "taken")
    total = game.total_cycles
    assert total == r.cycle
    game.reset()
    assert game.episode == 1 and game.cycle == 0 and not game.done
    assert game.total_cycles == total


def test_snapshot_shapes_and_copies():
    task = TaskConfig(4, 3)
    game = KeepawayGame(task, seed=0)
    s = game.snapshot()
    assert s["keepers"].shape == (4, 2) and s["takers"].shape == (3, 2)
    assert s["ball"].shape == (2,) and s["keeper_body"].shape == (4,)
    assert s["keeper_vel"].shape == (4, 2) and s["taker_body"].shape == (3,)
    s["ball"][:] = 99.0
    assert game.snapshot()["ball"][0] != 99.0
    assert game.state(0).dtype == np.float64 and game.state(0).shape == (19,)


@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3), TaskConfig(5, 4)])
def test_same_seed_gives_bit_identical_trajectories(task):
    def trace(seed):
        game = KeepawayGame(task, seed=seed)
        pol = make_policy("hand_coded", task)
        out = []
        for _ in range(3):
            while not game.done:
                game.step({k: pol(game.state(k)) for k in game.deciding_keepers()})
                s = game.snapshot()
                out.append(np.concatenate([s["keepers"].ravel(), s["takers"].ravel(), s["ball"],
                                           s["keeper_body"], s["ball_vel"]]))
            game.reset()
        return np.array(out)

    a, b, c = trace(7), trace(7), trace(8)
    assert a.shape == b.shape and np.array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_noise_switch_changes_motion():
    pos = np.array([[0.0, 0.0], [-7.0, 0.0], [0.0, 5.0], [9.0, -9.0], [8.5, -9.0],
                    [-3.0, -3.0]])
    vel = np.zeros_like(pos)
    vel[-1] = (1.5, 0.3)
    out = []
    for noise in (False, True):
        game = KeepawayGame(TaskConfig(), seed=0, noise=noise)
        game.set_world(pos, vel)
        game.step({})
        out.append(game.snapshot()["ball"])
    assert tuple(out[0]) == pytest.approx((-1.5, -2.7))
    assert not np.array_equal(out[0], out[1])
    assert np.all(np.abs(out[1] - out[0]) <= 0.05 * np.hypot(1.5, 0.3) + 1e-12)
