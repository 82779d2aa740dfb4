"""Offline training of a value representation toward target Q-values, with a held-out split.

The shared last step of Algorithms 2a, 2c and 2d: given (s, a, target) examples, run passes of
the learner's own supervised update (`train_toward`) and report the RMS error on held-out
examples before and after.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from keeper_agents.representations.base import ValueRepresentation
from transfer_tools.errors import TransferError
from transfer_tools.methods.result import Progress


@dataclass(frozen=True)
class ValueExamples:
    """Supervised examples for a value learner: Q(states[i], actions[i]) -> targets[i]."""

    states: np.ndarray  # (N, n_state_vars)
    actions: np.ndarray  # (N,)
    targets: np.ndarray  # (N,) cycles
    group: np.ndarray  # (N,) the experience row each example came from (for the split)

    def __len__(self) -> int:
        return len(self.targets)

    def take(self, mask: np.ndarray) -> "ValueExamples":
        return ValueExamples(self.states[mask], self.actions[mask], self.targets[mask],
                             self.group[mask])


def examples_from_q(states: np.ndarray, actions: np.ndarray, q: np.ndarray,
                    rows: np.ndarray, all_actions: bool = True) -> ValueExamples:
    """(s, a, Q) examples: every action's recorded Q (all_actions) or the chosen one only."""
    if all_actions:
        n, k = q.shape
        return ValueExamples(np.repeat(states, k, axis=0), np.tile(np.arange(k), n),
                             q.reshape(-1), np.repeat(rows, k))
    return ValueExamples(states, actions, q[np.arange(len(actions)), actions], rows)


def split_rows(rows: np.ndarray, holdout: float, seed: int) -> np.ndarray:
    """Boolean mask over distinct experience rows: True = held out."""
    unique = np.unique(rows)
    n_out = int(round(holdout * len(unique)))
    if holdout > 0 and len(unique) > 1:
        n_out = min(max(n_out, 1), len(unique) - 1)
    out = np.random.default_rng(seed).permutation(unique)[:n_out]
    return np.isin(rows, out)


def rmse(target: ValueRepresentation, ex: ValueExamples) -> float:
    """RMS error of the target's Q on examples (NaN without examples)."""
    if len(ex) == 0:
        return float("nan")
    pred = np.array([target.q_values(s)[a] for s, a in zip(ex.states, ex.actions)])
    return float(np.sqrt(np.mean((pred - ex.targets) ** 2)))


def agreement(policy, states: np.ndarray, actions: np.ndarray) -> float:
    """Fraction of states where policy(state) == the recorded action (NaN without states)."""
    if len(states) == 0:
        return float("nan")
    return float(np.mean([policy(s) == a for s, a in zip(states, actions)]))


def greedy_action(rep: ValueRepresentation):
    """A value learner's greedy action, ties to the lowest index (deterministic)."""
    return lambda s: int(np.argmax(rep.q_values(s)))


def fit_value(target: ValueRepresentation, ex: ValueExamples, passes: int, holdout: float,
              seed: int, progress: Progress | None = None) -> tuple[dict, int, int, float]:
    """Train `target` on the non-held-out examples; (fit, n_train, n_heldout, seconds)."""
    if not isinstance(target, ValueRepresentation):
        raise TransferError(f"target {target.name!r} is not a value-function learner")
    finite = np.isfinite(ex.targets) & np.isfinite(ex.states).all(axis=1)
    ex = ex.take(finite)
    if len(ex) == 0:
        raise TransferError("no usable (state, action, value) examples in the experience")
    held = split_rows(ex.group, holdout, seed)
    train, test = ex.take(~held), ex.take(held)
    fit = {"heldout_rmse_before": rmse(target, test)}
    t0 = time.perf_counter()
    for p in range(int(passes)):
        train_rmse = target.train_toward(train.states, train.actions, train.targets, passes=1)
        if progress is not None:
            progress(p + 1, int(passes), {"train_rmse": train_rmse})
    seconds = time.perf_counter() - t0
    fit["train_rmse"] = rmse(target, train)
    fit["heldout_rmse"] = rmse(target, test)
    return fit, len(train), len(test), seconds
