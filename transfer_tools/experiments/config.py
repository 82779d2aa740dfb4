"""Scenario configs: typed dataclasses in code, YAML at the edge, errors that name the field.

A scenario is a set of named arms run for `trials` seeds; each arm optionally trains a source,
records experience from it, transfers with a named method and then learns the target on-line.
`quick:` in the YAML is a partial override (same layout, arms keyed by name) used by `--quick`.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import yaml

from keepaway_sim.outputs import safe_name
from keepaway_sim.validation import check_number
from keepaway_sim.typed import build

SCENARIO_DIR = Path(__file__).parent / "scenarios"

TASK_METHODS = ("task", "task_and_representation")  # source and target tasks differ


def transfer_methods() -> dict:
    """The registered transfer methods (transfer_tools.methods.registry.METHODS), by name."""
    from transfer_tools.methods.registry import METHODS
    return METHODS


@dataclass(frozen=True)
class LearnerSpec:
    """Keepers learning on-line: representation, task and simulated hours."""

    LIMITS: ClassVar[dict[str, str]] = {"hours": "[0, 100000]", "region_size_m": "[8, 68]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    representation: str
    """registered representation name (cmac, cmac2d, rbf, nn, neat)"""
    hours: float
    """simulated hours of on-line learning (36,000 cycles each)"""
    task: str = "3v2"
    """NvM task name"""
    region_size_m: float = 20.0
    """side of the square region (m)"""
    physics: str = "v9"
    """simulator physics preset (keepaway_sim.params.PHYSICS_PRESETS: v9, server19)"""
    params: dict = field(default_factory=dict)
    """representation parameters (unknown keys are rejected)"""
    shared: bool = False
    """one representation shared by all keepers (the usual set-up for NEAT)"""
    noise: bool = True
    """simulator noise"""
    population_parallel: bool = False
    """neat only: evaluate a whole generation at once in the batched kernel, genome j on game
    (seed, generation, j) (keeper_agents.neat_generations)"""


@dataclass(frozen=True)
class CollectSpec:
    """Recording experience tuples from the trained source (its time counts in total time)."""

    LIMITS: ClassVar[dict[str, str]] = {"tuples": "[1, 100000000]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    tuples: int
    """experience tuples to keep, the last ones recorded: one per decision plus one terminal
    tuple per recorded keeper and episode (the trial reports both counts)"""
    learning: bool = False
    """keep learning and exploring while recording (the last tuples of training); else greedy"""
    keepers: list | None = None
    """keeper ids whose decisions are recorded; None = all keepers"""


@dataclass(frozen=True)
class ArmSpec:
    """One arm: [source -> collect -> method ->] on-line target learning."""

    name: str
    """arm name, used for files and comparisons"""
    target: LearnerSpec
    """the learner whose curve is the result"""
    source: LearnerSpec | None = None
    """trained first (its hours count in total time); None = no transfer"""
    collect: CollectSpec | None = None
    """experience recorded from the source (ORT methods)"""
    method: str | None = None
    """transfer method name (transfer_tools.methods.registry.METHODS); None = no transfer"""
    method_params: dict = field(default_factory=dict)
    """method parameters (the method's params dataclass; unknown keys are rejected)"""


@dataclass(frozen=True)
class Comparison:
    """A transfer arm against its no-transfer baseline."""

    transfer: str
    """name of the transfer arm"""
    baseline: str
    """name of the no-transfer arm"""


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims and the metric that checks it."""

    LIMITS: ClassVar[dict[str, str]] = {"comparison": "[0, 1000]", "tolerance": "[0, 10]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    text: str
    """the claim as the paper states it"""
    metric: str
    """starts_higher | better_until_h | threshold_total_h | threshold_target_h | final_not_worse |
    baseline_threshold_h | best_block_s (transfer_tools.experiments.verdicts)"""
    comparison: int = 0
    """index into comparisons"""
    paper: float | None = None
    """the paper's number for the metric, if it gives one"""
    tolerance: float = 0.2
    """relative tolerance: ours agrees if within tolerance * paper of the paper's number; for
    final_not_worse the non-inferiority margin as a share of baseline's last block
    (transfer_tools.experiments.verdicts states every rule)"""
    paper_is_bound: bool = False
    """the paper's number is an upper bound ("under 100 h"): ours agrees if it is at most that"""


@dataclass(frozen=True)
class Scenario:
    """A paper experiment (or a user's): arms, trials, statistics settings."""

    LIMITS: ClassVar[dict[str, str]] = {"trials": "[1, 100000]", "seed": "[0, 2**63]",
                                        "block_hours": "(0, 100000]", "threshold_s": "(0, 1e6]",
                                        "alpha": "(0, 0.5)", "champion_episodes": "[0, 1000000]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    name: str
    """scenario name (file stem)"""
    arms: list[ArmSpec]
    """the arms, each run once per trial"""
    comparisons: list[Comparison]
    """transfer vs baseline pairs to test and plot"""
    description: str = ""
    """one paragraph: what the scenario shows"""
    trials: int = 10
    """independent trials (seeds) per arm"""
    seed: int = 0
    """base seed; trial i's seed is derived from (seed, i)"""
    block_hours: float = 1.0
    """curve block length (simulated hours) for means, CIs and tests"""
    threshold_s: float | None = None
    """hold-time threshold (s) for time-to-threshold"""
    alpha: float = 0.05
    """significance level of the per-block Welch tests (Holm-adjusted over a comparison's
    blocks)"""
    champion_episodes: int = 0
    """the paper's NEAT protocol: > 0 makes a neat target's curve each generation's champion
    played greedily for this many episodes (the paper: 1,000), at the simulated hours of
    on-line training when the generation ended; these episodes are not training time.
    0: the curve is the on-line episodes"""
    claims: list[Claim] = field(default_factory=list)
    """the paper's claims checked in the report"""
    quick: dict | None = None
    """partial override applied by --quick"""


METRICS = ("starts_higher", "better_until_h", "threshold_total_h", "threshold_target_h",
           "final_not_worse", "baseline_threshold_h", "best_block_s")


# semantic checks ----------------------------------------------------------------------------
def fixed_policies() -> list[str]:
    """Benchmark keeper policies usable as a (non-learning) source: hand_coded, random, ..."""
    from keepaway_sim import POLICIES
    return sorted(POLICIES)


def _check_learner(spec: LearnerSpec, where: str, source: bool = False) -> None:
    from keeper_agents.representations import REGISTRY
    from keepaway_sim.typed import resolve_params
    from keepaway_sim import TaskConfig
    from keepaway_sim.params import check_physics_name
    try:
        check_physics_name(spec.physics)
    except ValueError as e:
        raise ValueError(f"{where}.physics: {e}") from None
    if source and spec.representation in fixed_policies():
        if spec.hours != 0 or spec.params:
            raise ValueError(f"{where}.hours: a fixed policy source ({spec.representation}) "
                             f"does not learn: use hours: 0 and no params")
        return
    if spec.representation not in REGISTRY:
        extra = f" (sources may also be fixed policies {fixed_policies()})" if source else ""
        raise ValueError(f"{where}.representation: unknown representation "
                         f"{spec.representation!r}; valid: {sorted(REGISTRY)}{extra}")
    if not spec.hours > 0:
        raise ValueError(f"{where}.hours: must be > 0, got {spec.hours}")
    if spec.population_parallel and spec.representation != "neat":
        raise ValueError(f"{where}.population_parallel: only for neat, not "
                         f"{spec.representation!r}")
    try:
        TaskConfig.from_name(spec.task, spec.region_size_m)
    except ValueError as e:
        raise ValueError(f"{where}.task: {e}") from None
    try:
        resolve_params(REGISTRY[spec.representation].Params, spec.params)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{where}.params: {e}") from None


def _kind(representation: str) -> set[str]:
    from keeper_agents.representations import REGISTRY
    from keeper_agents.representations.base import ValueRepresentation
    from keeper_agents.representations.tiled import TiledValueRepresentation
    if representation not in REGISTRY:
        return {"policy", "fixed"}
    cls = REGISTRY[representation]
    kinds = {"policy"} if not issubclass(cls, ValueRepresentation) else {"value"}
    if issubclass(cls, TiledValueRepresentation):
        kinds.add("tiled")
    return kinds


def _check_arm(arm: ArmSpec, where: str) -> None:
    from keepaway_sim.typed import resolve_params
    _check_learner(arm.target, f"{where}.target")
    if arm.source is not None:
        _check_learner(arm.source, f"{where}.source", source=True)
    methods = transfer_methods()
    if arm.method is None:
        if arm.source is not None or arm.collect is not None or arm.method_params:
            raise ValueError(f"{where}.method: missing; source/collect/method_params need a "
                             f"transfer method; valid: {sorted(methods)}")
        return
    if arm.method not in methods:
        raise ValueError(f"{where}.method: unknown method {arm.method!r}; "
                         f"valid: {sorted(methods)}")
    m = methods[arm.method]
    if arm.source is None:
        raise ValueError(f"{where}.source: missing; method {arm.method} needs a source")
    if m.needs_experience and arm.collect is None:
        raise ValueError(f"{where}.collect: missing; method {arm.method} learns from recorded "
                         f"tuples")
    if not m.needs_experience and arm.collect is not None:
        raise ValueError(f"{where}.collect: method {arm.method} records no tuples; remove it")
    if arm.collect is not None:
        if arm.collect.tuples < 1:
            raise ValueError(f"{where}.collect.tuples: must be >= 1, got {arm.collect.tuples}")
        if arm.collect.keepers is not None:
            from keepaway_sim import TaskConfig
            n = TaskConfig.from_name(arm.source.task).n_keepers
            if not arm.collect.keepers or not all(
                    isinstance(k, int) and 0 <= k < n for k in arm.collect.keepers):
                raise ValueError(f"{where}.collect.keepers: keeper ids in 0..{n - 1} or null, "
                                 f"got {arm.collect.keepers}")
    try:
        resolve_params(m.params, arm.method_params)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{where}.method_params: {e}") from None
    src_kind, tgt_kind = _kind(arm.source.representation), _kind(arm.target.representation)
    if m.target_kind != "any" and m.target_kind not in tgt_kind:
        raise ValueError(f"{where}.target.representation: method {arm.method} needs a "
                         f"{m.target_kind} target, {arm.target.representation!r} is not")
    if arm.method in ("complexify", "value_to_value") and "value" not in src_kind:
        raise ValueError(f"{where}.source.representation: method {arm.method} needs a value "
                         f"source, {arm.source.representation!r} is not")
    if arm.method == "complexify" and not ("tiled" in src_kind and "tiled" in tgt_kind):
        raise ValueError(f"{where}.source.representation: complexify needs tiled (cmac, "
                         f"cmac2d, rbf) source and target")
    same = (arm.source.task, arm.source.region_size_m) == (arm.target.task,
                                                          arm.target.region_size_m)
    if arm.method not in TASK_METHODS and not same:
        raise ValueError(f"{where}.target.task: method {arm.method} needs the source's task "
                         f"({arm.source.task}); valid for task transfer: {list(TASK_METHODS)}")
    if arm.method == "task" and arm.source.representation != arm.target.representation:
        raise ValueError(f"{where}.target.representation: method task keeps the "
                         f"representation ({arm.source.representation}); use "
                         f"task_and_representation")


def validate(sc: Scenario) -> Scenario:
    """Semantic checks beyond types; ValueError names the field and what is valid."""
    safe_name(sc.name, "scenario name")  # used as a file name inside --out
    for name in ("trials", "seed", "champion_episodes"):  # also here: the CLI overrides them
        check_number(getattr(sc, name), f"{sc.name}.{name}", Scenario.LIMITS[name], integer=True)
    if not sc.arms:
        raise ValueError(f"{sc.name}.arms: at least one arm is needed")
    names = [a.name for a in sc.arms]
    for i, arm in enumerate(sc.arms):
        if not arm.name or not arm.name.replace("_", "").replace("-", "").isalnum():
            raise ValueError(f"{sc.name}.arms[{i}].name: letters, digits, _ and - only, got "
                             f"{arm.name!r}")
        if names.count(arm.name) > 1:
            raise ValueError(f"{sc.name}.arms[{i}].name: duplicate arm name {arm.name!r}")
        _check_arm(arm, f"{sc.name}.arms[{arm.name}]")
    for i, c in enumerate(sc.comparisons):
        for side in ("transfer", "baseline"):
            if getattr(c, side) not in names:
                raise ValueError(f"{sc.name}.comparisons[{i}].{side}: unknown arm "
                                 f"{getattr(c, side)!r}; valid: {names}")
    for i, claim in enumerate(sc.claims):
        if claim.metric not in METRICS:
            raise ValueError(f"{sc.name}.claims[{i}].metric: unknown metric {claim.metric!r}; "
                             f"valid: {list(METRICS)}")
        if not 0 <= claim.comparison < len(sc.comparisons):
            raise ValueError(f"{sc.name}.claims[{i}].comparison: index out of range "
                             f"0..{len(sc.comparisons) - 1}")
        if ((claim.metric.startswith("threshold") or claim.metric == "baseline_threshold_h")
                and sc.threshold_s is None):
            raise ValueError(f"{sc.name}.threshold_s: claim {i} ({claim.metric}) needs it")
    return sc


# YAML edge ------------------------------------------------------------------------------------
def _merge(base: dict, over: dict, where: str) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if key == "arms" and isinstance(value, dict):
            arms = {a.get("name"): a for a in out.get("arms", [])}
            for name, patch in value.items():
                if name not in arms:
                    raise ValueError(f"{where}.arms.{name}: unknown arm; valid: {list(arms)}")
                arms[name].update(_merge(arms[name], patch or {}, f"{where}.arms.{name}"))
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value, f"{where}.{key}")
        else:
            out[key] = copy.deepcopy(value)
    return out


def from_dict(data: dict, name: str, quick: bool = False) -> Scenario:
    """A validated Scenario from parsed YAML (with the `quick` override applied if asked)."""
    if not isinstance(data, dict):
        raise ValueError(f"{name}: a scenario file must be a mapping, got {type(data).__name__}")
    data = dict(data)
    data.setdefault("name", name)
    if quick:
        over = data.get("quick")
        if not isinstance(over, dict):
            raise ValueError(f"{name}.quick: missing; --quick needs a quick override mapping")
        data = _merge(data, over, f"{name}.quick")
    return validate(build(Scenario, data, str(data["name"])))


def scenario_names() -> list[str]:
    """The scenarios shipped with the package."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def load(name_or_path: str | Path, quick: bool = False) -> Scenario:
    """A shipped scenario by name, or a user's YAML file by path."""
    path = Path(name_or_path)
    if not path.suffix:
        path = SCENARIO_DIR / f"{name_or_path}.yaml"
        if not path.exists():
            raise ValueError(f"unknown scenario {str(name_or_path)!r}; valid: {scenario_names()} "
                             f"or a path to a .yaml file")
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as e:
        raise ValueError(f"{path}: cannot read scenario ({e.strerror})") from None
    except yaml.YAMLError as e:
        raise ValueError(f"{path}: not valid YAML ({str(e).splitlines()[0]})") from None
    return from_dict(data, path.stem, quick)


def to_dict(sc: Scenario) -> dict:
    """The resolved scenario as plain data (saved beside the results)."""
    from keeper_agents.representations import REGISTRY
    from keepaway_sim.typed import resolve_params
    d = dataclasses.asdict(sc)
    d.pop("quick", None)
    for arm in d["arms"]:
        for role in ("source", "target"):
            spec = arm[role]
            if spec is not None and spec["representation"] in REGISTRY:
                params = resolve_params(REGISTRY[spec["representation"]].Params, spec["params"])
                spec["params"] = dataclasses.asdict(params)
        if arm["method"] is not None:
            m = transfer_methods()[arm["method"]]
            arm["method_params"] = dataclasses.asdict(resolve_params(m.params,
                                                                     arm["method_params"]))
    return d
