"""`SmdpKeeper`: one keeper's SMDP bookkeeping around a representation, with atomic swap.

Rules (reference: keepaway.md): a keeper's first decision in an episode starts its trajectory;
each later decision learns from the previous one with reward = cycles since it; at the episode
end a keeper that decided makes one final update (terminal). gamma = 1.
"""

from __future__ import annotations

import threading
from typing import Callable

import numpy as np

from keeper_agents.representations.base import Representation

# hook(state, action, reward, q_values, terminal): one experience tuple per decision (q_values:
# those the action was chosen from, before the update it triggers), one terminal tuple
# (state/action None) carrying the final reward; see docs/architecture.md.
ExperienceHook = Callable[[np.ndarray | None, int | None, int, np.ndarray | None, bool], None]


class SmdpKeeper:
    """Turns a stream of decisions and episode ends into Sarsa transitions for a representation."""

    def __init__(self, representation: Representation, learning: bool = True,
                 on_experience: ExperienceHook | None = None):
        self._rep = representation
        self._lock = threading.Lock()
        self._prev: tuple[np.ndarray, int] | None = None
        self.learning = learning
        self.on_experience = on_experience
        self.decisions = 0

    @property
    def representation(self) -> Representation:
        return self._rep

    @property
    def in_episode(self) -> bool:
        """True after this keeper's first decision of the current episode."""
        return self._prev is not None

    def decide(self, state: np.ndarray, reward: int) -> int:
        """Choose an action; learn from the previous decision (reward = cycles since it)."""
        state = np.array(state, dtype=np.float64)
        with self._lock:
            rep, learn = self._rep, self._prev is not None and self.learning
            if self.on_experience is None:
                action = int(rep.act_and_learn(self._prev[0], self._prev[1], reward, state)
                             if learn else rep.act(state))
            else:  # the hook gets the Q-values the action was chosen from (before learning)
                action, q = (rep.act_and_learn_with_q(self._prev[0], self._prev[1], reward, state)
                             if learn else rep.act_with_q(state))
                action = int(action)
                self.on_experience(state, action, reward if self._prev is not None else 0, q,
                                   False)
            self._prev = (state, action)
            self.decisions += 1
            return action

    def end_episode(self, reward: int, duration_cycles: int, notify: bool = True) -> None:
        """Final update (reward = cycles from the last decision to the end); `notify` tells the
        representation the episode length (off for all but one keeper sharing a learner)."""
        with self._lock:
            if self._prev is not None:
                if self.learning:
                    self._rep.learn(self._prev[0], self._prev[1], reward, None, None)
                if self.on_experience is not None:
                    self.on_experience(None, None, reward, None, True)
            self._prev = None
            if notify:
                self._rep.end_episode(duration_cycles)

    def reset(self) -> None:
        """Drop the unfinished trajectory without learning from it (its episode end was missed)."""
        with self._lock:
            self._prev = None

    def swap(self, new: Representation, keep_trajectory: bool = True) -> Representation:
        """Atomically replace the representation (between two decisions); returns the old one.

        With keep_trajectory the pending decision is completed by the new representation."""
        if (new.n_inputs, new.n_actions) != (self._rep.n_inputs, self._rep.n_actions):
            raise ValueError(f"new representation has {new.n_inputs} inputs / {new.n_actions} "
                             f"actions, the keeper needs {self._rep.n_inputs} / "
                             f"{self._rep.n_actions}")
        with self._lock:
            old, self._rep = self._rep, new
            if not keep_trajectory:
                self._prev = None
            return old
