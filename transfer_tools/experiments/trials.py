"""One trial of one arm: [train source -> record tuples -> transfer ->] learn the target on-line.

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


def run_trial(scenario: Scenario, arm_name: str, trial: int) -> TrialResult:
    """Run one arm of one trial in this process (deterministic given the scenario seed)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from keeper_agents.trainer import keeper_seeds
    arm: ArmSpec = next(a for a in scenario.arms if a.name == arm_name)
    seed = trial_seed(scenario.seed, trial)
    phases: list[tuple[str, np.ndarray, np.ndarray, float]] = []  # name, hours, holds, start
    info: dict[str, Any] = {}
    t0 = time.perf_counter()
    offset = 0.0
    sources = None
    experience = None
    if arm.source is not None and arm.source.hours == 0:
        from transfer_tools.experience.collect import FixedPolicy
        sources = [FixedPolicy(learner_task(arm.source), arm.source.representation,
                               derive_seed(seed, 1))]
    elif arm.source is not None:
        src = train_learner(arm.source, derive_seed(seed, 1))
        sources = src.representations
        offset = src.total_cycles / CYCLES_PER_HOUR
        phases.append(("source", src.sim_hours, src.hold_time_s, 0.0))
        info["source_wall_s"] = round(src.wall_s, 3)
    if arm.collect is not None:
        from transfer_tools.experience.collect import play
        c = arm.collect
        for r in sources:
            r.explore = c.learning
        agents = None if c.keepers is None else [f"keeper_{k}" for k in c.keepers]
        t1 = time.perf_counter()
        res = play(learner_task(arm.source), sources, seed=derive_seed(seed, 3), rows=c.tuples,
                   learning=c.learning, record=True, record_agents=agents,
                   noise=arm.source.noise)
        experience = res.experience
        hours = np.cumsum(np.round(res.hold_time_s * 10.0)) / CYCLES_PER_HOUR
        phases.append(("collect", hours, res.hold_time_s, offset))
        collect_h = res.total_cycles / CYCLES_PER_HOUR
        info.update(collect_hours=collect_h, tuples=int(len(experience)),
                    decisions=int(experience.decisions.sum()),
                    collect_wall_s=round(time.perf_counter() - t1, 3))
        offset += collect_h
    tgt = arm.target
    tseed = derive_seed(seed, 2, arm_key(arm.name))
    reps = None
    if arm.method is not None:
        from transfer_tools.experiments.methods import apply
        task = learner_task(tgt)
        n = 1 if tgt.shared else task.n_keepers
        params = dict(arm.method_params)
        t1 = time.perf_counter()
        result = apply(arm.method, params, sources, experience, tgt.representation, task,
                       dict(tgt.params), keeper_seeds(tseed, n))
        reps = result.representations
        info.update({f"transfer_{k}": v for k, v in result.info.items()})
        info["transfer_wall_s"] = round(time.perf_counter() - t1, 3)
    champions = None
    if scenario.champion_episodes > 0 and tgt.representation == "neat":
        champions = ChampionCurve(learner_task(tgt), scenario.champion_episodes, tseed, tgt.noise,
                                  generation=0 if reps is None else reps[0].generation)
    out = train_learner(tgt, tseed, reps, champions)
    if champions is None:
        phases.append(("target", out.sim_hours, out.hold_time_s, offset))
    else:
        phases.append(("target", np.array(champions.hours), np.array(champions.holds), offset))
        info.update(curve="champion", champion_episodes=scenario.champion_episodes,
                    generations=len(champions.hours), online_episodes=int(len(out.sim_hours)),
                    online_mean_hold_s=round(float(np.mean(out.hold_time_s)), 4)
                    if len(out.hold_time_s) else None,
                    champion_eval_hours=round(champions.eval_cycles / CYCLES_PER_HOUR, 4))
    info["target_wall_s"] = round(out.wall_s, 3)
    info["wall_s"] = round(time.perf_counter() - t0, 3)
    names = [p for p, h, _, _ in phases for _ in range(len(h))]
    return TrialResult(
        arm=arm.name, trial=trial, seed=seed, phase=names,
        phase_hours=np.concatenate([h for _, h, _, _ in phases]),
        total_hours=np.concatenate([h + start for _, h, _, start in phases]),
        hold_time_s=np.concatenate([y for _, _, y, _ in phases]),
        offset_hours=offset, info=info)
