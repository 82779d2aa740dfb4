"""Swap requests: validate at once (a bad request changes nothing), prepare in the background.

Methods: `fresh` (new representation), `checkpoint` (load source_path), and every transfer method
of transfer_tools.methods.registry (`complexify`, alias `complexification`, from the keeper's
current representation; `value_to_value`, `policy_to_value`, ... from the experience recorded in
the bag source_path). `check_request` raises ValueError with the reason; `prepare` builds. Both may
import a plugin (torch for nn): keepers run them off the decision thread; `check_name` never
imports one.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any

from keeper_agents.representations import load_representation, make_representation
from keeper_agents.representations.base import ValueRepresentation
from keeper_agents.representations.registry import REGISTRY, representation_class
from keepaway_sim.typed import resolve_params

REGISTRY_NAMES = frozenset(iter(REGISTRY))  # the names only: iterating imports no plugin

FRESH = "fresh"
CHECKPOINT = "checkpoint"
ALIASES = {"complexification": "complexify"}


def transfer_methods() -> dict:
    """transfer_tools' registered methods (empty if that package is not installed)."""
    try:
        from transfer_tools.methods.registry import METHODS
    except ImportError:
        return {}
    return METHODS


def method_names() -> list[str]:
    return [FRESH, CHECKPOINT, *sorted(transfer_methods()), *sorted(ALIASES)]


@dataclass(frozen=True)
class SwapPlan:
    """A checked swap request."""

    representation: str
    params: dict[str, Any]
    method: str
    source_path: str


def check_name(representation: str) -> None:
    """ValueError unless `representation` is a registered name (imports no plugin)."""
    if representation not in REGISTRY_NAMES:
        raise ValueError(f"unknown representation {representation!r}; "
                         f"valid: {sorted(REGISTRY_NAMES)}")


def normal_method(method: str) -> str:
    """The method a request names, aliases resolved ("" = fresh); no import."""
    return ALIASES.get(method, method or FRESH)


def check_request(representation: str, parameters: str, method: str,
                  source_path: str) -> SwapPlan:
    """A SwapPlan from the service fields, or ValueError saying what is wrong."""
    method = normal_method(method)
    transfers = transfer_methods()
    if method not in (FRESH, CHECKPOINT, *transfers):
        raise ValueError(f"unknown method {method!r}; valid: {method_names()}")
    try:
        params = json.loads(parameters) if parameters.strip() else {}
    except json.JSONDecodeError as e:
        raise ValueError(f"parameters must be a JSON object: {e}") from None
    if not isinstance(params, dict):
        raise ValueError(f"parameters must be a JSON object, got {type(params).__name__}")
    if method == CHECKPOINT:
        if not source_path:
            raise ValueError("method 'checkpoint' needs source_path (a checkpoint .npz)")
        if not os.path.isfile(source_path):
            raise ValueError(f"checkpoint {source_path!r} does not exist")
        return SwapPlan(representation, params, method, source_path)
    cls = representation_class(representation)  # ValueError listing the valid names
    resolve_params(cls.Params, params)  # ValueError for unknown keys
    if method in transfers:
        m = transfers[method]
        if m.needs_experience and not source_path:
            raise ValueError(f"method {method!r} needs source_path (a bag with experience)")
        if source_path and not os.path.isfile(source_path):
            raise ValueError(f"bag {source_path!r} does not exist")
        is_value = issubclass(cls, ValueRepresentation)
        if (m.target_kind == "value" and not is_value) or (m.target_kind == "policy"
                                                           and is_value):
            raise ValueError(f"method {method!r} cannot train a {representation!r} target "
                             f"(it needs a {m.target_kind} learner)")
    return SwapPlan(representation, params, method, source_path)


def prepare(plan: SwapPlan, task, seed: int, current=None, agent: str | None = None):
    """Build the representation the plan asks for (may take long: run off the hot path).

    `current` is a snapshot of the keeper's representation (the source of complexify)."""
    if plan.method == CHECKPOINT:
        rep = load_representation(plan.source_path, task)
        if plan.representation and rep.name != plan.representation:
            raise ValueError(f"checkpoint {plan.source_path!r} holds {rep.name!r}, "
                             f"not {plan.representation!r}")
        return rep
    target = make_representation(plan.representation, task, plan.params, seed)
    if plan.method == FRESH:
        return target
    from transfer_tools.experience.table import read_experience
    experience = read_experience(plan.source_path, agent) if plan.source_path else None
    return transfer_methods()[plan.method].run(target, experience, current).target
