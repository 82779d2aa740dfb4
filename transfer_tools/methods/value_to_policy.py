"""ORT value -> policy (Taylor & Stone 2007, Algorithm 2b), e.g. `rbf` -> `neat`.

The source recorded (s, a) tuples while it acted; a NEAT population evolves offline with fitness
= the number of recorded actions a network reproduces (highest output = the recorded action),
then goes on with on-line NEAT. Also policy -> policy when the source was itself a policy.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from keeper_agents.representations.neat_policy import NeatPolicy
from transfer_tools.errors import TransferError
from transfer_tools.experience.table import ExperienceTable
from transfer_tools.methods.result import Progress, TransferResult
from transfer_tools.methods.value_fit import split_rows


@dataclass(frozen=True)
class ValueToPolicyParams:
    """Offline evolution of Algorithm 2b."""

    LIMITS: ClassVar[dict[str, str]] = {"generations": "[1, 1000000]", "holdout": "[0, 1)",
                                        "seed": "[0, 2**63]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    generations: int = 100  # offline generations (the paper: 100, population 100)
    holdout: float = 0.1  # fraction of tuples held out to measure action agreement
    seed: int = 0  # seeds the held-out split


def action_examples(exp: ExperienceTable) -> tuple[np.ndarray, np.ndarray]:
    """(states, actions) of the recorded decisions."""
    rows = np.flatnonzero(exp.decisions & np.isfinite(exp.state).all(axis=1))
    if len(rows) == 0:
        raise TransferError("no recorded decisions in the experience")
    return exp.state[rows], exp.action[rows]


def evolve_to_match(target: NeatPolicy, states: np.ndarray, actions: np.ndarray,
                    generations: int, holdout: float, seed: int, method: str,
                    progress: Progress | None = None) -> TransferResult:
    """Evolve `target` so its networks reproduce `actions` in `states`."""
    if not isinstance(target, NeatPolicy):
        raise TransferError(f"{method} needs a policy-search target (neat), got {target.name!r}")
    held = split_rows(np.arange(len(actions)), holdout, seed)
    xs, ys = states[~held], actions[~held]

    def matches(policy) -> float:
        return float(np.sum(policy(xs) == ys))

    t0 = time.perf_counter()
    best = 0.0
    for g in range(int(generations)):
        best = max(best, target.evolve_offline(matches, 1))
        if progress is not None:
            progress(g + 1, int(generations), {"agreement": best / max(len(ys), 1)})
    seconds = time.perf_counter() - t0
    champion = target.policy(target.champion()) if target.champion() is not None else None
    fit = {"train_agreement": best / max(len(ys), 1)}
    if champion is not None and held.any():
        fit["heldout_agreement"] = float(np.mean(champion(states[held]) == actions[held]))
    return TransferResult(method, target, int(len(ys)), int(held.sum()), fit, seconds)


def value_to_policy(exp: ExperienceTable, target: NeatPolicy,
                    params: ValueToPolicyParams | None = None,
                    progress: Progress | None = None) -> TransferResult:
    """Evolve NEAT offline to reproduce the recorded actions (Algorithm 2b)."""
    p = params or ValueToPolicyParams()
    states, actions = action_examples(exp)
    return evolve_to_match(target, states, actions, p.generations, p.holdout, p.seed,
                           "value_to_policy", progress)
