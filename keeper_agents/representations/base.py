"""The `Representation` interface every keeper learner implements (learner contract).

A representation is a learning method plus its function approximator and parameterisation
(Taylor & Stone 2007). Keepers call `act` at each SMDP decision, `learn` with the transition
since the previous decision (None next state = episode end), and `end_episode` once per episode.
"""

from __future__ import annotations

import dataclasses
import os
from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from keeper_agents.checkpoint import write_checkpoint
from keepaway_sim.typed import resolve_params
from keepaway_sim.validation import check_number


def task_to_dict(task) -> dict[str, Any]:
    """The task's constructor fields (TaskConfig) as a JSON-safe dict."""
    return {"n_keepers": int(task.n_keepers), "n_takers": int(task.n_takers),
            "region_size_m": float(task.region_size_m)}


def task_from_dict(d: Mapping[str, Any]):
    """Rebuild the simulator's TaskConfig from `task_to_dict` output."""
    try:
        from keepaway_sim import TaskConfig
    except ImportError:  # package __init__ not exporting it (yet)
        from keepaway_sim.task import TaskConfig
    return TaskConfig(**d)


def params_to_dict(params) -> dict[str, Any]:
    """A Params dataclass as a JSON-safe dict."""
    return dataclasses.asdict(params)


def _rng_state(rng: np.random.Generator) -> dict:
    return rng.bit_generator.state


class Representation(ABC):
    """Base class: name, Params dataclass, act / q_values / learn / end_episode / save."""

    name: ClassVar[str] = ""
    Params: ClassVar[type]

    def __init__(self, task, params=None, seed: int = 0):
        self.task = task
        self.params = resolve_params(type(self).Params, params)
        self.seed = check_number(seed, f"{self.name} seed", "[0, 2**63]", integer=True)
        self.n_inputs = int(task.n_state_vars)
        self.n_actions = int(task.n_actions)
        self.rng = np.random.default_rng(self.seed)
        self._explore = True

    @property
    def explore(self) -> bool:
        """True while learning (exploring); False plays greedily / the champion (evaluation)."""
        return self._explore

    @explore.setter
    def explore(self, value: bool) -> None:
        self._explore = bool(value)
        self._explore_changed()

    def _explore_changed(self) -> None:
        """Hook for representations that cache what they act with."""

    @abstractmethod
    def act(self, state: np.ndarray) -> int:
        """Action for a state (exploring unless `explore` is False)."""

    def q_values(self, state: np.ndarray) -> np.ndarray | None:
        """Q(s, .) for every action, or None for policy-search representations."""
        return None

    @abstractmethod
    def learn(self, state, action: int, reward: float, next_state, next_action) -> None:
        """One SMDP update; next_state/next_action None mean the episode ended."""

    def act_and_learn(self, prev_state, prev_action: int, reward: float, state) -> int:
        """act(state), then learn the transition that led to it (one call per SMDP decision)."""
        action = self.act(state)
        self.learn(prev_state, prev_action, reward, state, action)
        return action

    def act_with_q(self, state: np.ndarray) -> tuple[int, np.ndarray | None]:
        """act(state) and the Q(s, .) it chose from (None for policy-search representations)."""
        return self.act(state), self.q_values(state)

    def act_and_learn_with_q(self, prev_state, prev_action: int, reward: float,
                             state) -> tuple[int, np.ndarray | None]:
        """act_and_learn, also returning the Q(s, .) the action was chosen from (pre-update)."""
        action, q = self.act_with_q(state)
        self.learn(prev_state, prev_action, reward, state, action)
        return action, q

    def end_episode(self, duration_cycles: int) -> None:
        """Called once per finished episode with its duration (cycles)."""

    # persistence -----------------------------------------------------------------------------
    @abstractmethod
    def state_arrays(self) -> dict[str, np.ndarray]:
        """Learned arrays to save."""

    def state_json(self) -> dict[str, Any]:
        """Learned JSON-safe state to save beside the arrays."""
        return {"rng": _rng_state(self.rng)}

    @abstractmethod
    def restore(self, arrays: dict[str, np.ndarray], state: dict[str, Any]) -> None:
        """Inverse of state_arrays/state_json (called on a freshly built instance)."""

    def _restore_rng(self, state: dict[str, Any]) -> None:
        if "rng" in state:
            self.rng.bit_generator.state = state["rng"]

    def save(self, path: str | os.PathLike) -> Path:
        """Write this representation (name, params, task, weights) to an npz checkpoint."""
        header = {"name": self.name, "params": params_to_dict(self.params),
                  "task": task_to_dict(self.task), "seed": self.seed, "state": self.state_json()}
        return write_checkpoint(path, header, self.state_arrays())

    def describe(self) -> str:
        """One line: name and parameters."""
        return f"{self.name}({params_to_dict(self.params)})"


class ValueRepresentation(Representation):
    """A Sarsa learner over Q(s, a): epsilon-greedy with random tie breaking."""

    @property
    def epsilon(self) -> float:
        return self.params.epsilon

    @abstractmethod
    def q_values(self, state: np.ndarray) -> np.ndarray:
        """Q(s, .) for every action."""

    def greedy(self, q: np.ndarray) -> int:
        """argmax with random tie breaking."""
        values = q.tolist()
        top = max(values)
        best = [i for i, v in enumerate(values) if v == top]
        return best[0] if len(best) == 1 else best[int(self.rng.integers(len(best)))]

    def _q_for_action_choice(self, state: np.ndarray) -> np.ndarray:
        """Q(s, .) used by act (subclasses may return a cached, read-only array)."""
        return self.q_values(state)

    def act(self, state: np.ndarray) -> int:
        if self.explore and self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        return self.greedy(self._q_for_action_choice(state))

    def act_with_q(self, state: np.ndarray) -> tuple[int, np.ndarray]:
        if self.explore and self.rng.random() < self.epsilon:
            action = int(self.rng.integers(self.n_actions))
            return action, self.q_values(state)
        q = self._q_for_action_choice(state)
        return self.greedy(q), np.array(q, dtype=np.float64)

    @abstractmethod
    def update_toward(self, state: np.ndarray, action: int, target: float) -> float:
        """One supervised step of Q(state, action) toward `target`; returns the error before."""

    offline_batch: ClassVar[int] = 1
    """tuples per train_toward step: 1 = update_toward per tuple, more = update_toward_batch"""

    def update_toward_batch(self, states, actions, targets) -> np.ndarray:
        """One supervised step on a minibatch; returns the errors before (default: per tuple)."""
        return np.array([self.update_toward(s, int(a), float(t))
                         for s, a, t in zip(states, actions, targets)])

    def train_toward(self, states, actions, targets, passes: int = 1,
                     shuffle: bool = True) -> float:
        """Offline training toward target Q-values (ORT); returns the last pass's RMS error."""
        states = np.asarray(states, dtype=np.float64)
        actions = np.asarray(actions, dtype=np.int64)
        targets = np.asarray(targets, dtype=np.float64)
        if not (len(states) == len(actions) == len(targets)):
            raise ValueError("states, actions and targets must have the same length")
        sq = 0.0
        for _ in range(passes):
            order = self.rng.permutation(len(states)) if shuffle else np.arange(len(states))
            sq = 0.0
            if self.offline_batch > 1:
                for j in range(0, len(order), self.offline_batch):
                    b = order[j:j + self.offline_batch]
                    err = self.update_toward_batch(states[b], actions[b], targets[b])
                    sq += float(np.dot(err, err))
                continue
            for i in order:
                sq += self.update_toward(states[i], int(actions[i]), float(targets[i])) ** 2
        return float(np.sqrt(sq / max(len(states), 1)))
