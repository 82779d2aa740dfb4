"""ORT value -> value (Taylor & Stone 2007, Algorithm 2a), e.g. `cmac` -> `rbf` or `cmac` -> `nn`.

The source recorded (s, a, Q(s, a)) tuples while it acted (Experience q_values / q_chosen); the
target learns offline to predict those values (every action's recorded Q, or the chosen one),
with its own supervised update, then goes on learning on-line.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from transfer_tools.errors import TransferError
from transfer_tools.experience.table import ExperienceTable
from transfer_tools.methods.result import Progress, TransferResult
from transfer_tools.methods.value_fit import examples_from_q, fit_value


@dataclass(frozen=True)
class ValueToValueParams:
    """Offline training of Algorithm 2a."""

    LIMITS: ClassVar[dict[str, str]] = {"passes": "[1, 100000]", "holdout": "[0, 1)",
                                        "seed": "[0, 2**63]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    passes: int = 5  # passes over the recorded tuples
    all_actions: bool = True  # train Q(s, a) for every action with a recorded Q-value
    holdout: float = 0.1  # fraction of tuples held out to measure the fit
    seed: int = 0  # seeds the held-out split


def value_examples(exp: ExperienceTable, all_actions: bool = True):
    """(s, a, Q) examples of the decisions that carry Q-values."""
    rows = np.flatnonzero(exp.decisions)
    if all_actions:
        rows = rows[np.isfinite(exp.q_values[rows]).all(axis=1)]
        q = exp.q_values[rows]
    else:
        rows = rows[np.isfinite(exp.q_chosen[rows])]
        q = np.full((len(rows), exp.num_keepers), np.nan)
        q[np.arange(len(rows)), exp.action[rows]] = exp.q_chosen[rows]
    if len(rows) == 0:
        raise TransferError("Algorithm 2a needs recorded Q-values; this experience has none "
                            "(recorded from a policy learner? use policy_to_value)")
    return examples_from_q(exp.state[rows], exp.action[rows], q, rows, all_actions)


def value_to_value(exp: ExperienceTable, target, params: ValueToValueParams | None = None,
                   progress: Progress | None = None) -> TransferResult:
    """Train value learner `target` offline on the recorded Q-values (Algorithm 2a)."""
    p = params or ValueToValueParams()
    ex = value_examples(exp, p.all_actions)
    fit, n_train, n_test, secs = fit_value(target, ex, p.passes, p.holdout, p.seed, progress)
    return TransferResult("value_to_value", target, n_train, n_test, fit, secs)
