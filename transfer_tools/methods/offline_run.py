"""One offline transfer run (source check, target built, method run): shared by the `transfer`
CLI and the offline keeper node, so both give the same result on the same tuples and seed."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from keeper_agents.representations import load_representation, make_representation
from keepaway_sim import TaskConfig
from transfer_tools.experience.table import ExperienceTable
from keepaway_sim.validation import check_number
from transfer_tools.methods.registry import get_method


@dataclass(frozen=True)
class TransferSpec:
    """What to transfer into: the method, the target and their parameters."""

    method: str = "value_to_value"
    """transfer method (transfer_tools.methods.registry.METHODS)"""
    target: str = "rbf"
    """target representation name"""
    target_params: dict = field(default_factory=dict)
    """target parameters"""
    target_task: str = ""
    """target task ("" = the experience's, else the source's, else 3v2)"""
    region_size_m: float = 0.0
    """target region side, m (0 = the experience's, else the source's, else 20)"""
    params: dict = field(default_factory=dict)
    """method parameters"""
    mapping: str = ""
    """inter-task mapping file or bundled name (task methods)"""
    source: str = ""
    """source checkpoint (.npz) or the name of the representation that must have acted"""
    seed: int = 0
    """seed of the target"""


def check_spec(spec: TransferSpec) -> None:
    """ValueError naming the option (--method, --target, --target-params, --params, --seed) that
    is wrong, before any tuple is read."""
    from keepaway_sim.typed import resolve_params
    from keeper_agents.representations.registry import representation_class
    method = get_method(spec.method)
    resolve_params(representation_class(spec.target).Params, spec.target_params,
                   "--target-params")
    params = dict(spec.params)
    if spec.mapping:
        params["mapping"] = spec.mapping
    resolve_params(method.params, params, "--params")
    check_number(spec.seed, "--seed", "[0, 2**32)", integer=True)
    if spec.region_size_m:
        check_number(spec.region_size_m, "--region-size", "[8, 68]")


def run_transfer(spec: TransferSpec, exp: ExperienceTable | None, origin: str,
                 say: Callable[[str], Any] = print, progress=None):
    """Check the source against the experience from `origin`, build the target, run the method."""
    check_spec(spec)
    method = get_method(spec.method)
    if exp is None and method.needs_experience:
        raise ValueError(f"method {method.name} needs --bag")
    source = None
    if Path(spec.source).suffix == ".npz":
        source = load_representation(spec.source)
        say(f"source {spec.source}: {source.name} for {source.task.name}")
    elif spec.source and exp is not None:
        used = sorted(set(exp.representation[exp.decisions].tolist()))
        if used != [spec.source]:
            raise ValueError(f"{origin}: recorded by {used}, not {spec.source!r}")
    task_name = spec.target_task or (exp.task if exp is not None else
                                     source.task.name if source is not None else "3v2")
    region = spec.region_size_m or (exp.region_size_m if exp is not None else
                                    source.task.region_size_m if source is not None else 20.0)
    task = TaskConfig.from_name(task_name, region)
    params = dict(spec.params)
    if spec.mapping:
        params["mapping"] = spec.mapping
    target = make_representation(spec.target, task, spec.target_params, spec.seed)
    say(f"{method.name} ({method.algorithm}): {method.description}; target "
        f"{target.name} for {task.name}")
    result = method.run(target, exp, source, params, progress)
    say(f"fit: {result.summary()}")
    return result
