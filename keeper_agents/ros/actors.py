"""What a keeper node acts with: a learning SmdpKeeper or a fixed benchmark policy.

Both expose decide(state, reward) -> action, end_episode(reward, cycles), drop_trajectory(),
`name` and `q_values(state)`; experience tuples go to `on_experience` (SmdpKeeper's hook shape).
"""

from __future__ import annotations

import numpy as np


class LearningActor:
    """A representation learning through SmdpKeeper (swappable)."""

    def __init__(self, representation, learning: bool, on_experience):
        from keeper_agents.smdp_keeper import SmdpKeeper
        self.keeper = SmdpKeeper(representation, learning=learning, on_experience=on_experience)

    @property
    def name(self) -> str:
        return self.keeper.representation.name

    @property
    def representation(self):
        return self.keeper.representation

    def decide(self, state: np.ndarray, reward: int) -> int:
        return self.keeper.decide(state, reward)

    def end_episode(self, reward: int, cycles: int) -> None:
        self.keeper.end_episode(reward, cycles)

    def drop_trajectory(self) -> None:
        """Forget the unfinished trajectory (its episode end was missed)."""
        self.keeper.reset()

    def swap(self, new):
        return self.keeper.swap(new)


class PolicyActor:
    """A benchmark policy (hand_coded, random, always_hold): acts, never learns."""

    def __init__(self, policy, on_experience):
        self.policy = policy
        self.name = policy.name
        self.representation = None
        self.on_experience = on_experience
        self._in_episode = False

    def decide(self, state: np.ndarray, reward: int) -> int:
        action = int(self.policy(state))
        self.on_experience(state, action, reward if self._in_episode else 0, None, False)
        self._in_episode = True
        return action

    def end_episode(self, reward: int, cycles: int) -> None:
        if self._in_episode:
            self.on_experience(None, None, reward, None, True)
        self._in_episode = False

    def drop_trajectory(self) -> None:
        self._in_episode = False
