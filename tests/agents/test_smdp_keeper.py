"""SMDP bookkeeping: first decision starts a trajectory, later ones learn, the end is terminal."""

from dataclasses import dataclass

import numpy as np
import pytest

from keeper_agents.representations import make_representation
from keeper_agents.representations.base import Representation
from keeper_agents.smdp_keeper import SmdpKeeper


@dataclass(frozen=True)
class _Params:
    action: int = 1


class Recorder(Representation):
    """A fixed-action representation that records what the keeper asks it to learn."""

    name = "recorder"
    Params = _Params

    def __init__(self, task, params=None, seed=0):
        super().__init__(task, params, seed)
        self.updates, self.episodes = [], []

    def act(self, state):
        return self.params.action

    def learn(self, state, action, reward, next_state, next_action):
        self.updates.append((None if state is None else float(state[0]), action, reward,
                             None if next_state is None else float(next_state[0]), next_action))

    def end_episode(self, duration_cycles):
        self.episodes.append(duration_cycles)

    def state_arrays(self):
        return {}

    def restore(self, arrays, state):
        pass


def s(x):
    v = np.zeros(13)
    v[0] = x
    return v


def test_decisions_become_smdp_transitions(task):
    rep = Recorder(task)
    k = SmdpKeeper(rep)
    assert k.decide(s(1), 0) == 1 and rep.updates == []  # first decision: no update
    k.decide(s(2), 7)
    k.decide(s(3), 4)
    k.end_episode(5, 16)
    assert rep.updates == [(1, 1, 7, 2, 1), (2, 1, 4, 3, 1), (3, 1, 5, None, None)]
    assert rep.episodes == [16] and not k.in_episode
    k.end_episode(0, 3)  # an episode without a decision: no update, still counted
    assert len(rep.updates) == 3 and rep.episodes == [16, 3]


def test_experience_hook_sees_each_decision_and_the_terminal_reward(task):
    seen = []
    k = SmdpKeeper(Recorder(task), on_experience=lambda *t: seen.append(t))
    k.decide(s(1), 0)
    k.decide(s(2), 6)
    k.end_episode(3, 9)
    assert [(t[1], t[2], t[4]) for t in seen] == [(1, 0, False), (1, 6, False), (None, 3, True)]


def test_swap_is_atomic_and_completes_the_pending_decision(task):
    old, new = Recorder(task), Recorder(task, {"action": 2})
    k = SmdpKeeper(old)
    k.decide(s(1), 0)
    assert k.swap(new) is old and k.representation is new
    assert k.decide(s(2), 5) == 2
    assert new.updates == [(1, 1, 5, 2, 2)] and old.updates == []


def test_swap_rejects_a_representation_for_another_task(task):
    from keepaway_sim import TaskConfig
    k = SmdpKeeper(make_representation("cmac", task))
    with pytest.raises(ValueError, match="needs 13 / 3"):
        k.swap(make_representation("cmac", TaskConfig(4, 3)))


def test_learning_off_only_acts(task):
    rep = Recorder(task)
    k = SmdpKeeper(rep, learning=False)
    k.decide(s(1), 0)
    k.decide(s(2), 3)
    k.end_episode(1, 4)
    assert rep.updates == [] and rep.episodes == [4]


def test_reset_drops_the_unfinished_trajectory_without_learning(task):
    rep = Recorder(task)
    k = SmdpKeeper(rep)
    k.decide(s(1), 0)
    k.reset()
    assert not k.in_episode and k.representation is rep
    k.decide(s(2), 9)  # starts a new trajectory: nothing learned from s(1)
    k.end_episode(4, 5)
    assert rep.updates == [(2, 1, 4, None, None)] and rep.episodes == [5]


@pytest.mark.parametrize("name", ["cmac", "rbf", "nn"])
def test_hook_gets_the_q_values_the_action_was_chosen_from(name, task):
    rng = np.random.default_rng(3)
    states = rng.uniform(0, 15, size=(40, task.n_state_vars))
    params = {"epsilon": 0.3}  # exploring decisions get Q-values too
    seen = []
    hooked = SmdpKeeper(make_representation(name, task, params, 5),
                        on_experience=lambda *t: seen.append(t))
    plain = SmdpKeeper(make_representation(name, task, params, 5))
    for i, st in enumerate(states):
        before = plain.representation.q_values(st)
        assert hooked.decide(st, i % 7) == plain.decide(st, i % 7)
        np.testing.assert_array_equal(seen[-1][3], before)
    np.testing.assert_array_equal(hooked.representation.q_values(states[0]),
                                  plain.representation.q_values(states[0]))
