"""ORT policy -> policy by imitation (the paper's future work), e.g. `neat` -> `neat` or `nn`.

A policy-search target (neat) evolves to reproduce the recorded actions (as Algorithm 2b). A
value-learning target (e.g. `nn`) imitates through values, as Algorithm 2c: the return of the
chosen action, `factor` x it for the others, so its greedy action is the recorded one; the fit
reported is its action agreement on held-out decisions.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from keeper_agents.representations.neat_policy import NeatPolicy
from transfer_tools.experience.table import ExperienceTable
from transfer_tools.methods.policy_to_value import return_examples
from transfer_tools.methods.result import Progress, TransferResult
from transfer_tools.methods.value_fit import agreement, fit_value, greedy_action, split_rows
from transfer_tools.methods.value_to_policy import action_examples, evolve_to_match


@dataclass(frozen=True)
class PolicyToPolicyParams:
    """Imitation of a recorded policy."""

    LIMITS: ClassVar[dict[str, str]] = {"generations": "[1, 1000000]", "factor": "[0, 1]",
                                        "passes": "[1, 100000]", "holdout": "[0, 1)",
                                        "seed": "[0, 2**63]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    generations: int = 100  # offline generations for a neat target
    factor: float = 0.9  # non-chosen action factor for a value-learning target
    passes: int = 5  # passes over the tuples for a value-learning target
    holdout: float = 0.1  # fraction of tuples held out to measure the fit
    seed: int = 0  # seeds the held-out split


def policy_to_policy(exp: ExperienceTable, target, params: PolicyToPolicyParams | None = None,
                     progress: Progress | None = None) -> TransferResult:
    """Make `target` act like the recorded policy."""
    p = params or PolicyToPolicyParams()
    if isinstance(target, NeatPolicy):
        states, actions = action_examples(exp)
        return evolve_to_match(target, states, actions, p.generations, p.holdout, p.seed,
                               "policy_to_policy", progress)
    ex = return_examples(exp, p.factor)
    fit, n_train, n_test, secs = fit_value(target, ex, p.passes, p.holdout, p.seed, progress)
    rows = np.unique(ex.group)
    held = rows[split_rows(rows, p.holdout, p.seed)]
    fit["heldout_agreement"] = agreement(greedy_action(target), exp.state[held],
                                         exp.action[held])
    return TransferResult("policy_to_policy", target, n_train, n_test, fit, secs)
