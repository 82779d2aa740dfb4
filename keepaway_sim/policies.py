"""Benchmark keeper policies (random, always_hold, hand_coded): state vector -> macro action.

hand_coded (UT Keepaway benchmark): hold if the closest taker is farther than 5 m; else score
hold = 90 and teammate i = 4 * min_j dist(Ki,Tj) + min_j ang(Ki,K1,Tj) and take the argmax,
ties to the lower index. The kernel versions serve the batched runners (policies.KERNEL_IDS).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

from keepaway_sim.noise import make_rng
from keepaway_sim.state_vars import state_vector
from keepaway_sim.task import TaskConfig

HAND_CODED_HOLD_DIST_M = 5.0  # closest taker farther than this: hold
HAND_CODED_HOLD_SCORE = 90.0  # the hold action's score otherwise


@njit(cache=True)
def hand_coded_action(state, n, m):
    """Hand-coded keeper action from a state vector (reference order)."""
    if state[n] > HAND_CODED_HOLD_DIST_M:  # dist(K1, T1)
        return 0
    g6 = 2 * n + 2 * m - 1  # min_j dist(Ki, Tj)
    g7 = 3 * n + 2 * m - 2  # min_j ang(Ki, K1, Tj)
    best = 0
    best_score = HAND_CODED_HOLD_SCORE
    for i in range(1, n):
        score = 4.0 * state[g6 + i - 1] + state[g7 + i - 1]
        if score > best_score:
            best_score = score
            best = i
    return best


KERNEL_RANDOM = 0
KERNEL_ALWAYS_HOLD = 1
KERNEL_HAND_CODED = 2
KERNEL_IDS = {"random": KERNEL_RANDOM, "always_hold": KERNEL_ALWAYS_HOLD,
              "hand_coded": KERNEL_HAND_CODED}


@njit(cache=True)
def kernel_action(policy_id, pos, k, n, m, u):
    """Action of keeper k under a kernel policy; ``u`` is its uniform for the random policy."""
    if policy_id == KERNEL_RANDOM:
        return min(int(u * n), n - 1)
    if policy_id == KERNEL_ALWAYS_HOLD:
        return 0
    return hand_coded_action(state_vector(pos, k, n, m), n, m)


class Policy:
    """Maps a state vector (float64, task.n_state_vars) to a macro action in 0..n-1."""

    name = "policy"

    def __init__(self, task: TaskConfig, seed: int | Sequence[int] = 0):
        self.task = task
        self.seed = seed

    def __call__(self, state: np.ndarray) -> int:
        return self.act(state)

    def act(self, state: np.ndarray) -> int:  # pragma: no cover - overridden
        raise NotImplementedError


class RandomPolicy(Policy):
    """Uniform over the n actions, from its own seeded generator."""

    name = "random"

    def __init__(self, task: TaskConfig, seed: int | Sequence[int] = 0):
        super().__init__(task, seed)
        self._rng = make_rng(seed)

    def act(self, state: np.ndarray) -> int:
        return int(self._rng.integers(self.task.n_actions))


class AlwaysHoldPolicy(Policy):
    """Always HoldBall (action 0)."""

    name = "always_hold"

    def act(self, state: np.ndarray) -> int:
        return 0


class HandCodedPolicy(Policy):
    """The UT Keepaway hand-coded benchmark (module docstring)."""

    name = "hand_coded"

    def act(self, state: np.ndarray) -> int:
        return int(hand_coded_action(np.asarray(state, dtype=np.float64),
                                     self.task.n_keepers, self.task.n_takers))


POLICIES: dict[str, type[Policy]] = {
    "random": RandomPolicy,
    "always_hold": AlwaysHoldPolicy,
    "hand_coded": HandCodedPolicy,
}


def check_policy_name(name: str) -> str:
    """Return name if it is a benchmark policy, else ValueError listing the valid names."""
    if name not in POLICIES:
        raise ValueError(f"unknown policy {name!r}; valid: {', '.join(sorted(POLICIES))}")
    return name


def make_policy(name: str, task: TaskConfig, seed: int | Sequence[int] = 0) -> Policy:
    """Benchmark policy by name (random, always_hold, hand_coded)."""
    return POLICIES[check_policy_name(name)](task, seed)
