"""ORT policy -> value (Taylor & Stone 2007, Algorithm 2c), e.g. `neat` -> `rbf`.

The source recorded (s, a, r) tuples; each decision's undiscounted return to its episode's end
is the target for Q(s, a) of the chosen action, and `factor` (0.9 in the paper) times it for
every action not chosen. The target trains offline on those values, then learns on-line.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from transfer_tools.errors import TransferError
from transfer_tools.experience.table import ExperienceTable, episode_returns
from transfer_tools.methods.result import Progress, TransferResult
from transfer_tools.methods.value_fit import ValueExamples, examples_from_q, fit_value


@dataclass(frozen=True)
class PolicyToValueParams:
    """Offline training of Algorithm 2c."""

    LIMITS: ClassVar[dict[str, str]] = {"factor": "[0, 1]", "passes": "[1, 100000]",
                                        "holdout": "[0, 1)", "seed": "[0, 2**63]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    factor: float = 0.9  # target of a non-chosen action = factor x the chosen action's return
    passes: int = 5  # passes over the tuples
    holdout: float = 0.1  # fraction of tuples held out to measure the fit
    seed: int = 0  # seeds the held-out split


def return_targets(exp: ExperienceTable, factor: float = 0.9) -> tuple[np.ndarray, np.ndarray]:
    """(rows, Q targets (rows, n_actions)): the return for the chosen action, factor x it else."""
    returns = episode_returns(exp)
    rows = np.flatnonzero(exp.decisions & np.isfinite(returns))
    if len(rows) == 0:
        raise TransferError("no decision with a complete episode in the experience "
                            "(returns need the episode's terminal tuple)")
    q = np.repeat(factor * returns[rows, None], exp.num_keepers, axis=1)
    q[np.arange(len(rows)), exp.action[rows]] = returns[rows]
    return rows, q


def return_examples(exp: ExperienceTable, factor: float = 0.9) -> ValueExamples:
    """(s, a, target) examples for every action of every complete decision."""
    rows, q = return_targets(exp, factor)
    return examples_from_q(exp.state[rows], exp.action[rows], q, rows, all_actions=True)


def policy_to_value(exp: ExperienceTable, target, params: PolicyToValueParams | None = None,
                    progress: Progress | None = None) -> TransferResult:
    """Train value learner `target` offline on returns of a recorded policy (Algorithm 2c)."""
    p = params or PolicyToValueParams()
    ex = return_examples(exp, p.factor)
    fit, n_train, n_test, secs = fit_value(target, ex, p.passes, p.holdout, p.seed, progress)
    return TransferResult("policy_to_value", target, n_train, n_test, fit, secs)
