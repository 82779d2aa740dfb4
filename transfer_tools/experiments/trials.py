"""One trial of one arm: [train source -> record tuples -> transfer ->] learn the target on-line.

Each phase is a function (train_source, record_tuples, transfer_to_target, train_target), so a
benchmark can repeat a trial's phases; run_trial composes them.

Everything derives from the trial seed: the source game and keepers use (seed, 1), the
collection game (seed, 3), the target game and keepers (seed, 2, arm), the champion evaluation
of generation g (target seed, 5, g), so arms sharing a source spec train the same source in a
trial, and a trial gives the same curve wherever it runs.
"""

from __future__ import annotations

import os
import time
import zlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from keepaway_sim.clock import CYCLES_PER_HOUR
from transfer_tools.experiments.config import ArmSpec, LearnerSpec, Scenario


def derive_seed(*parts: int) -> int:
    """A 32-bit seed from a tuple of integers (numpy SeedSequence)."""
    return int(np.random.SeedSequence([int(p) for p in parts]).generate_state(1)[0])


def trial_seed(base_seed: int, trial: int) -> int:
    """The seed of trial `trial` of a scenario with base seed `base_seed`."""
    return derive_seed(base_seed, trial)


def arm_key(name: str) -> int:
    """A stable integer for an arm name (part of its target seed)."""
    return zlib.crc32(name.encode())


@dataclass
class TrialResult:
    """Episodes of one trial: phase ('source', 'collect', 'target'), hours into the phase,
    hours since the trial started (total time), hold time (s); plus what the phases did."""

    arm: str
    trial: int
    seed: int
    phase: list[str]
    phase_hours: np.ndarray
    total_hours: np.ndarray
    hold_time_s: np.ndarray
    offset_hours: float
    info: dict[str, Any] = field(default_factory=dict)


def learner_task(spec: LearnerSpec):
    """The TaskConfig a learner spec plays."""
    from keepaway_sim import TaskConfig
    return TaskConfig.from_name(spec.task, spec.region_size_m, spec.physics)


def train_learner(spec: LearnerSpec, seed: int, representations=None, after_episode=None):
    """Train a learner spec in this process (the runner's source and target phases)."""
    from keeper_agents.trainer import TrainConfig, train
    cfg = TrainConfig(representation=spec.representation, task=spec.task,
                      region_size_m=spec.region_size_m, physics=spec.physics,
                      hours=spec.hours, seed=seed,
                      params=dict(spec.params), shared=spec.shared, noise=spec.noise,
                      population_parallel=spec.population_parallel)
    return train(cfg, None, progress=False, representations=representations,
                 after_episode=after_episode)


class ChampionCurve:
    """The paper's NEAT protocol: after each generation of on-line evolution, the generation's
    champion (every keeper's, when they evolve independently) plays `episodes` greedy,
    non-learning episodes on games of its own, 100 at once in the batched kernel
    (keeper_agents.neat_generations.champion_episodes, seed (target seed, 5, generation));
    the point is (training hours when the generation ended, their mean hold time). Those
    episodes are not training time. Called after every on-line episode (turn-taking) or after
    every generation (population-parallel, already advanced): a point whenever the generation
    number has moved on from `generation`, the one in play when on-line training started."""

    def __init__(self, task, episodes: int, seed: int, noise: bool, generation: int = 0):
        self.task, self.episodes, self.seed, self.noise = task, int(episodes), seed, noise
        self.generation = int(generation)
        self.hours: list[float] = []
        self.holds: list[float] = []
        self.eval_cycles = 0

    def __call__(self, hours: float, reps) -> None:
        from keeper_agents.neat_generations import champion_episodes
        gen = reps[0].generation
        if gen == self.generation:
            return
        self.generation = gen
        holds, stepped = champion_episodes(self.task, reps, self.episodes,
                                           (self.seed, 5, gen), noise=self.noise)
        self.eval_cycles += stepped
        self.hours.append(hours)
        self.holds.append(float(holds.mean()))


@dataclass
class Phase:
    """One phase's episodes (hours into the phase, hold times in s), the simulated hours it
    took (the next phase starts that much later) and what it did."""

    name: str
    hours: np.ndarray
    holds: np.ndarray
    sim_hours: float
    info: dict[str, Any]


def target_seed(arm: ArmSpec, seed: int) -> int:
    """The target's seed in trial seed `seed`: (seed, 2, arm), so arms differ."""
    return derive_seed(seed, 2, arm_key(arm.name))


def target_keeper_seeds(arm: ArmSpec, seed: int) -> list[int]:
    """The seeds of the target's keepers (one when they share a representation)."""
    from keeper_agents.trainer import keeper_seeds
    n = 1 if arm.target.shared else learner_task(arm.target).n_keepers
    return keeper_seeds(target_seed(arm, seed), n)


def train_source(arm: ArmSpec, seed: int) -> tuple[list | None, Phase | None]:
    """The arm's source keepers on seed (seed, 1): trained (with its phase), a fixed policy
    (hours 0, no phase), or none."""
    if arm.source is None:
        return None, None
    if arm.source.hours == 0:
        from transfer_tools.experience.collect import FixedPolicy
        return [FixedPolicy(learner_task(arm.source), arm.source.representation,
                            derive_seed(seed, 1))], None
    src = train_learner(arm.source, derive_seed(seed, 1))
    return src.representations, Phase("source", src.sim_hours, src.hold_time_s,
                                      src.total_cycles / CYCLES_PER_HOUR,
                                      {"source_wall_s": round(src.wall_s, 3)})


def record_tuples(arm: ArmSpec, sources: list, seed: int) -> tuple[Any, Phase]:
    """The arm's recording from the source keepers on seed (seed, 3): (experience, phase)."""
    from transfer_tools.experience.collect import play
    c = arm.collect
    for r in sources:
        r.explore = c.learning
    agents = None if c.keepers is None else [f"keeper_{k}" for k in c.keepers]
    t1 = time.perf_counter()
    res = play(learner_task(arm.source), sources, seed=derive_seed(seed, 3), rows=c.tuples,
               learning=c.learning, record=True, record_agents=agents, noise=arm.source.noise)
    experience = res.experience
    hours = np.cumsum(np.round(res.hold_time_s * 10.0)) / CYCLES_PER_HOUR
    collect_h = res.total_cycles / CYCLES_PER_HOUR
    info = dict(collect_hours=collect_h, tuples=int(len(experience)),
                decisions=int(experience.decisions.sum()),
                collect_wall_s=round(time.perf_counter() - t1, 3))
    return experience, Phase("collect", hours, res.hold_time_s, collect_h, info)


def transfer_to_target(arm: ArmSpec, sources: list | None, experience,
                     seed: int) -> tuple[list, dict[str, Any]]:
    """The arm's transfer method from the source keepers (or their tuples) into fresh target
    keepers (seeds: target_keeper_seeds): (the keepers' representations, info)."""
    from transfer_tools.experiments.methods import apply
    tgt = arm.target
    t1 = time.perf_counter()
    result = apply(arm.method, dict(arm.method_params), sources, experience, tgt.representation,
                   learner_task(tgt), dict(tgt.params), target_keeper_seeds(arm, seed))
    info = {f"transfer_{k}": v for k, v in result.info.items()}
    info["transfer_wall_s"] = round(time.perf_counter() - t1, 3)
    return result.representations, info


def train_target(scenario: Scenario, arm: ArmSpec, seed: int, reps=None) -> Phase:
    """The target's on-line learning from `reps` (None: from scratch); its curve is the
    champions' when the scenario evaluates NEAT champions, else the on-line episodes."""
    tgt = arm.target
    tseed = target_seed(arm, seed)
    champions = None
    if scenario.champion_episodes > 0 and tgt.representation == "neat":
        champions = ChampionCurve(learner_task(tgt), scenario.champion_episodes, tseed, tgt.noise,
                                  generation=0 if reps is None else reps[0].generation)
    out = train_learner(tgt, tseed, reps, champions)
    sim_hours = out.total_cycles / CYCLES_PER_HOUR
    if champions is None:
        return Phase("target", out.sim_hours, out.hold_time_s, sim_hours,
                     {"target_wall_s": round(out.wall_s, 3)})
    info = dict(curve="champion", champion_episodes=scenario.champion_episodes,
                generations=len(champions.hours), online_episodes=int(len(out.sim_hours)),
                online_mean_hold_s=round(float(np.mean(out.hold_time_s)), 4)
                if len(out.hold_time_s) else None,
                champion_eval_hours=round(champions.eval_cycles / CYCLES_PER_HOUR, 4),
                target_wall_s=round(out.wall_s, 3))
    return Phase("target", np.array(champions.hours), np.array(champions.holds), sim_hours, info)


def trial_result(arm: ArmSpec, trial: int, seed: int, phases: list[Phase],
                 info: dict[str, Any]) -> TrialResult:
    """The phases' episodes in order, each phase starting when the one before it ended."""
    starts = [0.0]
    for p in phases[:-1]:
        starts.append(starts[-1] + p.sim_hours)
    return TrialResult(
        arm=arm.name, trial=trial, seed=seed, phase=[p.name for p in phases for _ in p.hours],
        phase_hours=np.concatenate([p.hours for p in phases]),
        total_hours=np.concatenate([p.hours + s for p, s in zip(phases, starts)]),
        hold_time_s=np.concatenate([p.holds for p in phases]),
        offset_hours=starts[-1], info=info)


def run_trial(scenario: Scenario, arm_name: str, trial: int) -> TrialResult:
    """Run one arm of one trial in this process (deterministic given the scenario seed)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    arm: ArmSpec = next(a for a in scenario.arms if a.name == arm_name)
    seed = trial_seed(scenario.seed, trial)
    t0 = time.perf_counter()
    sources, source = train_source(arm, seed)
    phases = [] if source is None else [source]
    experience = reps = None
    if arm.collect is not None:
        experience, collect = record_tuples(arm, sources, seed)
        phases.append(collect)
    info: dict[str, Any] = {k: v for p in phases for k, v in p.info.items()}
    if arm.method is not None:
        reps, transfer_info = transfer_to_target(arm, sources, experience, seed)
        info.update(transfer_info)
    phases.append(train_target(scenario, arm, seed, reps))
    info.update(phases[-1].info)
    info["wall_s"] = round(time.perf_counter() - t0, 3)
    return trial_result(arm, trial, seed, phases, info)
