"""Benchmark policies: contract over every registered policy, and hand-coded beats random."""

import numpy as np
import pytest
from scipy import stats

from keepaway_sim import POLICIES, KeepawayGame, TaskConfig, make_policy
from keepaway_sim.batched import run_episodes
from keepaway_sim.policies import hand_coded_action


@pytest.mark.parametrize("name", sorted(POLICIES))
@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3)])
def test_policy_contract(name, task):
    pol = make_policy(name, task, seed=0)
    game = KeepawayGame(task, seed=0)
    actions = {pol(game.state(k)) for k in range(task.n_keepers) for _ in range(20)}
    assert actions <= set(range(task.n_actions))
    assert pol.name == name


def test_random_policy_is_uniform_and_seeded():
    task = TaskConfig()
    s = np.zeros(task.n_state_vars)
    a = [make_policy("random", task, 3)(s) for _ in range(1)]
    p1, p2 = make_policy("random", task, 3), make_policy("random", task, 3)
    draws = [p1(s) for _ in range(3000)]
    assert draws[:50] == [p2(s) for _ in range(50)]
    counts = np.bincount(draws, minlength=3)
    assert stats.chisquare(counts).pvalue > 1e-3
    assert a[0] in (0, 1, 2)


def test_hand_coded_rule_on_constructed_states():
    n, m = 3, 2
    s = np.zeros(13)
    s[3] = 6.0  # dist(K1, T1) > 5: hold whatever the teammates look like
    s[9:11] = [20.0, 20.0]
    assert hand_coded_action(s, n, m) == 0
    s[3] = 3.0  # a taker close: compare 90 with 4 * dist + angle
    s[9:11], s[11:13] = [10.0, 20.0], [30.0, 5.0]   # scores 70, 85 -> hold
    assert hand_coded_action(s, n, m) == 0
    s[9:11], s[11:13] = [10.0, 20.0], [60.0, 5.0]   # scores 100, 85 -> pass to K2
    assert hand_coded_action(s, n, m) == 1
    s[9:11], s[11:13] = [10.0, 20.0], [30.0, 20.0]  # scores 70, 100 -> pass to K3
    assert hand_coded_action(s, n, m) == 2
    s[9:11], s[11:13] = [20.0, 20.0], [20.0, 20.0]  # tie 100, 100 -> lower index
    assert hand_coded_action(s, n, m) == 1


def test_hand_coded_holds_significantly_longer_than_random_and_always_hold():
    task = TaskConfig()
    hold = {name: 0.1 * run_episodes(task, name, 300, seed=4).cycles
            for name in ("hand_coded", "random", "always_hold")}
    for other in ("random", "always_hold"):
        t = stats.ttest_ind(hold["hand_coded"], hold[other], equal_var=False,
                            alternative="greater")
        assert t.pvalue < 1e-6, (other, t)
    assert hold["random"].mean() > hold["always_hold"].mean()
