"""Transfer methods by name (used by the CLI and the keeper node's swap service).

Each method runs `run(target, experience, source, params, progress) -> TransferResult`; params
are the method's dataclass, a mapping of its fields (unknown keys rejected), or None.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, ClassVar

import numpy as np

from keeper_agents.representations.base import ValueRepresentation
from keepaway_sim.typed import resolve_params
from transfer_tools.methods import complexification as cx
from transfer_tools.errors import TransferError
from transfer_tools.experience.table import ExperienceTable
from transfer_tools.methods.policy_to_policy import PolicyToPolicyParams, policy_to_policy
from transfer_tools.methods.policy_to_value import PolicyToValueParams, policy_to_value
from transfer_tools.methods.result import Progress, TransferResult
from transfer_tools.methods.task_transfer import TaskTransferParams, task_transfer
from transfer_tools.methods.value_to_policy import ValueToPolicyParams, value_to_policy
from transfer_tools.methods.value_to_value import ValueToValueParams, value_to_value


@dataclass(frozen=True)
class ComplexifyParams:
    """Complexification from a source checkpoint (Algorithm 1)."""

    CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {"rule": ("average", "q")}

    rule: str = "average"  # average: mean of the source weights W; q: the source's Q(s, a)
    prefill: bool = True  # with experience: fill the weights of its recorded states now


@dataclass(frozen=True)
class TransferMethod:
    """One registered transfer: name, the paper's algorithm, what it needs, how to run it."""

    name: str
    algorithm: str
    description: str
    params: type
    needs_experience: bool
    needs_source: bool
    target_kind: str  # value | policy | any
    fn: Callable[..., TransferResult]

    def run(self, target, experience: ExperienceTable | None = None, source=None,
            params: Any = None, progress: Progress | None = None) -> TransferResult:
        """Run the method; bad combinations raise TransferError saying what is needed."""
        p = resolve_params(self.params, params)
        if self.needs_experience and experience is None:
            raise TransferError(f"method {self.name} needs recorded experience (a bag)")
        if self.needs_source and source is None:
            raise TransferError(f"method {self.name} needs the source representation")
        is_value = isinstance(target, ValueRepresentation)
        if self.target_kind == "value" and not is_value:
            raise TransferError(f"method {self.name} needs a value-learning target (cmac, "
                                f"cmac2d, rbf, nn), got {target.name!r}")
        if self.target_kind == "policy" and is_value:
            raise TransferError(f"method {self.name} needs a policy-search target (neat), got "
                                f"{target.name!r}")
        if self.name not in ("task", "task_and_representation") and experience is not None \
                and experience.task != target.task.name:
            raise TransferError(f"experience is of task {experience.task}, target of "
                                f"{target.task.name}: use method task or "
                                "task_and_representation")
        if self.name == "task" and experience is not None:
            used = sorted(set(experience.representation[experience.decisions].tolist()))
            if used and used != [target.name]:
                raise TransferError(f"method task keeps the representation ({used} -> "
                                    f"{target.name!r}): use task_and_representation")
        return self.fn(target=target, experience=experience, source=source, params=p,
                       progress=progress)


def _complexify(target, experience, source, params, progress) -> TransferResult:
    cx.complexify(source, target, cx.ComplexificationParams(params.rule))
    fit: dict[str, float] = {}
    n = 0
    if experience is not None and params.prefill:
        states = experience.state[experience.decisions]
        fit["weights_set"] = float(cx.prefill(target, states))
        diffs = [np.abs(target.q_values(s) - source.q_values(s)).max() for s in states]
        fit["mean_abs_q_diff"] = float(np.mean(diffs)) if diffs else float("nan")
        n = len(states)
    return TransferResult("complexify", target, n, 0, fit, 0.0)


def _wrap(fn: Callable, name: str | None = None) -> Callable[..., TransferResult]:
    def run(target, experience, source, params, progress):
        if name is not None:
            return fn(experience, target, params, progress, method=name)
        return fn(experience, target, params, progress)
    return run


METHODS: dict[str, TransferMethod] = {m.name: m for m in (
    TransferMethod("complexify", "Algorithm 1", "on-line change to a richer tiling "
                   "(cmac -> cmac2d, more/finer tilings)", ComplexifyParams, False, True,
                   "value", _complexify),
    TransferMethod("value_to_value", "Algorithm 2a", "recorded Q-values -> another value "
                   "learner (cmac -> rbf, cmac -> nn)", ValueToValueParams, True, False,
                   "value", _wrap(value_to_value)),
    TransferMethod("value_to_policy", "Algorithm 2b", "recorded actions -> NEAT, fitness = "
                   "actions reproduced (rbf -> neat)", ValueToPolicyParams, True, False,
                   "policy", _wrap(value_to_policy)),
    TransferMethod("policy_to_value", "Algorithm 2c", "returns of a recorded policy -> value "
                   "learner (neat -> rbf)", PolicyToValueParams, True, False, "value",
                   _wrap(policy_to_value)),
    TransferMethod("task", "Algorithm 2d", "3v2 -> 4v3 through inter-task mappings, same "
                   "representation", TaskTransferParams, True, False, "value",
                   _wrap(task_transfer, "task")),
    TransferMethod("policy_to_policy", "future work", "imitation of a recorded policy "
                   "(neat -> neat, neat -> nn)", PolicyToPolicyParams, True, False, "any",
                   _wrap(policy_to_policy)),
    TransferMethod("task_and_representation", "future work (2d + 2a/2c)", "task and "
                   "representation at once (3v2 cmac -> 4v3 rbf)", TaskTransferParams, True,
                   False, "value", _wrap(task_transfer, "task_and_representation")),
)}


def get_method(name: str | TransferMethod) -> TransferMethod:
    """The method registered under `name`; unknown names list the valid ones."""
    if isinstance(name, TransferMethod):
        return name
    try:
        return METHODS[name]
    except (KeyError, TypeError):
        raise TransferError(f"unknown transfer method {name!r}; valid: {sorted(METHODS)}") \
            from None


def transfer(method: str, target, experience: ExperienceTable | None = None, source=None,
             params: Any = None, progress: Progress | None = None) -> TransferResult:
    """Run transfer `method` into `target` (see METHODS)."""
    return get_method(method).run(target, experience, source, params, progress)
