"""ORT task transfer (Taylor & Stone 2007, Algorithm 2d): 3v2 -> 4v3 through inter-task mappings.

Recorded source-task tuples are mapped into the target task: each target state variable is built
from its mapped source variable (rho_X), and by default a tuple trains the target actions that
map to the recorded source action (its images under rho_A), each with that action's value, as
the reference describes 2d (`all_actions=True` trains every target action, the old default).
Values are the recorded Q-values where present, else the returns of Algorithm 2c. The target
trains offline for several passes (5 in the paper), then on-line.
The same function transfers task and representation at once (e.g. 3v2 `cmac` -> 4v3 `rbf`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from transfer_tools.errors import MappingError
from transfer_tools.experience.table import ExperienceTable
from transfer_tools.methods.mapping import InterTaskMapping, default_mapping, load_mapping
from transfer_tools.methods.policy_to_value import return_targets
from transfer_tools.methods.result import Progress, TransferResult
from transfer_tools.methods.value_fit import ValueExamples, fit_value


@dataclass(frozen=True)
class TaskTransferParams:
    """Mapping and offline training of Algorithm 2d."""

    LIMITS: ClassVar[dict[str, str]] = {"passes": "[1, 100000]", "factor": "[0, 1]",
                                        "holdout": "[0, 1)", "seed": "[0, 2**63]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""
    CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {"values": ("auto", "q", "returns")}

    mapping: str | None = None  # mapping file or bundled name; None = <source>_to_<target>
    passes: int = 5  # passes over the mapped tuples (the paper: 5)
    values: str = "auto"  # q: recorded Q-values; returns: 2c returns; auto: q if recorded
    all_actions: bool = False  # False: the recorded action's images under rho_A; True: all
    factor: float = 0.9  # non-chosen action factor when values are returns
    holdout: float = 0.1  # fraction of tuples held out to measure the fit
    seed: int = 0  # seeds the held-out split


def resolve_mapping(exp: ExperienceTable, target, mapping: str | None) -> InterTaskMapping:
    """The mapping for experience of exp.task into the target's task, checked."""
    m = default_mapping(exp.task, target.task.name) if mapping is None else load_mapping(mapping)
    if (m.source_task, m.target_task) != (exp.task, target.task.name):
        raise MappingError(f"mapping {m.name} is {m.source_task} -> {m.target_task}, but the "
                           f"experience is {exp.task} and the target {target.task.name}")
    return m


def mapped_examples(exp: ExperienceTable, mapping: InterTaskMapping,
                    params: TaskTransferParams) -> ValueExamples:
    """Target-task (s, a, value) examples from source-task experience."""
    decisions = np.flatnonzero(exp.decisions)
    has_q = bool(len(decisions)) and np.isfinite(exp.q_values[decisions]).all()
    use_q = params.values == "q" or (params.values == "auto" and has_q)
    if params.values not in ("auto", "q", "returns"):
        raise MappingError(f"values must be auto, q or returns, got {params.values!r}")
    if use_q:
        rows = decisions[np.isfinite(exp.q_values[decisions]).all(axis=1)]
        q_src = exp.q_values[rows]
    else:
        rows, q_src = return_targets(exp, params.factor)
    states = mapping.map_states(exp.state[rows])
    q_tgt = mapping.map_q_values(q_src)
    n_tgt = len(mapping.action)
    if params.all_actions:
        keep = np.ones((len(rows), n_tgt), dtype=bool)
    else:
        keep = mapping.action[None, :] == exp.action[rows][:, None]
    r_idx, a_idx = np.nonzero(keep)
    return ValueExamples(states[r_idx], a_idx, q_tgt[r_idx, a_idx], rows[r_idx])


def task_transfer(exp: ExperienceTable, target, params: TaskTransferParams | None = None,
                  progress: Progress | None = None,
                  method: str = "task") -> TransferResult:
    """Train `target` (target task) offline on mapped source-task experience (Algorithm 2d)."""
    p = params or TaskTransferParams()
    mapping = resolve_mapping(exp, target, p.mapping)
    ex = mapped_examples(exp, mapping, p)
    fit, n_train, n_test, secs = fit_value(target, ex, p.passes, p.holdout, p.seed, progress)
    return TransferResult(method, target, n_train, n_test, fit, secs)
