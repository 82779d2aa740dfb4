"""In-process training: keepers learning on `keepaway_sim.KeepawayGame`, cycle by cycle.

Each keeper owns a representation (independent learners, as in the paper) unless `shared`;
every finished episode is one learning-curve row (simulated hours, episode, hold time in s).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from keeper_agents.episode_driver import Decide, Driven, EndEpisode, KeeperTeam, drive
from keeper_agents.representations import load_representation, make_representation
from keeper_agents.representations.base import Representation
from keeper_agents.representations.registry import representation_class
from keeper_agents.smdp_keeper import SmdpKeeper
from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.outputs import atomic_write_text
from keepaway_sim.typed import resolve_params
from keepaway_sim.validation import check_number

CURVE_HEADER = ("sim_hours", "episode", "hold_time_s", "wall_s")


@dataclass
class TrainConfig:
    """One training run (saved resolved beside its results as config.json)."""

    representation: str = "cmac"
    """registered representation name (cmac, cmac2d, rbf, nn, neat)"""
    task: str = "3v2"
    """NvM task name"""
    region_size_m: float = 20.0
    """side of the square region (m)"""
    physics: str = "v9"
    """simulator physics preset (keepaway_sim.params.PHYSICS_PRESETS: v9, server19)"""
    hours: float = 1.0
    """simulated hours to train (36,000 cycles each)"""
    seed: int = 0
    """seeds the game and every keeper's representation"""
    params: dict[str, Any] = field(default_factory=dict)
    """representation parameters (unknown keys are rejected)"""
    shared: bool = False
    """one representation shared by all keepers instead of one each"""
    noise: bool = True
    """simulator noise"""
    checkpoint_every_hours: float = 0.0
    """also checkpoint every so many simulated hours (0: only at the end)"""
    init_from: str | None = None
    """directory of keeper_<k>.npz / shared.npz checkpoints to start from"""
    max_wall_s: float = 0.0
    """stop at the first episode end after this much wall time (0: no limit)"""
    evaluate: bool = False
    """play without learning or exploring (greedy values / NEAT champion)"""
    population_parallel: bool = False
    """neat only: a whole generation at a time, genome j on game (seed, generation, j), all
    genomes at once in the batched kernel (keeper_agents.neat_generations)"""


@dataclass
class TrainResult:
    """What a run produced: per-episode end times (sim hours) and hold times (s)."""

    sim_hours: np.ndarray
    hold_time_s: np.ndarray
    total_cycles: int
    wall_s: float
    representations: list[Representation]

    @property
    def hours_per_wall_minute(self) -> float:
        return self.total_cycles / CYCLES_PER_HOUR / max(self.wall_s / 60.0, 1e-9)


def make_task(cfg: TrainConfig):
    """The config's TaskConfig, after checking its numbers (ValueError names the field)."""
    from keepaway_sim import TaskConfig
    for name, within, integer in (("hours", "[0, 100000]", False), ("seed", "[0, 2**32)", True),
                                  ("checkpoint_every_hours", "[0, 100000]", False),
                                  ("max_wall_s", "[0, 1e8]", False)):
        check_number(getattr(cfg, name), name, within, integer)
    return TaskConfig.from_name(cfg.task, cfg.region_size_m, cfg.physics)


def keeper_seeds(seed: int, n: int) -> list[int]:
    """Independent representation seeds for n keepers, derived from the run seed."""
    return [int(s) for s in np.random.SeedSequence([seed, 4]).generate_state(n)]


def build_representations(cfg: TrainConfig, task) -> list[Representation]:
    """One representation per keeper (or one shared), fresh or from `init_from`."""
    n = 1 if cfg.shared else task.n_keepers
    if cfg.init_from:
        names = ["shared.npz"] if cfg.shared else [f"keeper_{k}.npz" for k in range(n)]
        return [load_representation(Path(cfg.init_from) / f, task) for f in names]
    return [make_representation(cfg.representation, task, cfg.params, s)
            for s in keeper_seeds(cfg.seed, n)]


def resolved_config(cfg: TrainConfig) -> dict[str, Any]:
    """The config with the representation's full parameter set (defaults filled in)."""
    params = resolve_params(representation_class(cfg.representation).Params, cfg.params)
    return {**dataclasses.asdict(cfg), "params": dataclasses.asdict(params)}


def save_checkpoints(reps: list[Representation], out_dir: Path, shared: bool) -> list[Path]:
    names = ["shared.npz"] if shared else [f"keeper_{k}.npz" for k in range(len(reps))]
    return [r.save(out_dir / "checkpoints" / name) for r, name in zip(reps, names)]


class CurveWriter:
    """Appends learning-curve rows to a CSV file (flushed every episode) under a temporary name
    beside it, renamed over `path` at close (also after an error: the rows are a record)."""

    def __init__(self, path: Path):
        path.parent.mkdir(parents=True, exist_ok=True)
        self._t0 = time.perf_counter()
        self._path = path
        self._tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        self._f = self._tmp.open("w", newline="")
        self._w = csv.writer(self._f)
        self._w.writerow(CURVE_HEADER)

    def row(self, hours: float, episode: int, hold: float) -> None:
        wall = time.perf_counter() - self._t0
        self._w.writerow((f"{hours:.6f}", episode, f"{hold:.1f}", f"{wall:.3f}"))

    def close(self) -> None:
        self._f.close()
        os.replace(self._tmp, self._path)


def run_game(task, seed: int, noise: bool, hours: float, choose: Decide,
             episode_end: EndEpisode,
             on_episode: Callable[[float, int, float], None] | None = None,
             max_wall_s: float = 0.0):
    """One game for `hours` (or until max_wall_s at an episode end) through the episode driver:
    choose(keeper, state, reward) at decisions, episode_end(game, cycles) at ends,
    on_episode(end hours, episode, hold s) after each; returns (end hours, holds, cycles)."""
    from keepaway_sim import KeepawayGame
    game = KeepawayGame(task, seed=seed, noise=noise)
    deadline = time.perf_counter() + max_wall_s if max_wall_s > 0 else np.inf

    def after_episode(run: Driven) -> bool:
        if on_episode is not None:
            on_episode(run.end_cycles[-1] / CYCLES_PER_HOUR, len(run.durations) - 1,
                       0.1 * run.durations[-1])
        return time.perf_counter() > deadline

    run = drive(game, choose, episode_end, int(round(hours * CYCLES_PER_HOUR)), after_episode)
    return run.end_hours, run.hold_time_s, run.total_cycles


class _Progress:
    """tqdm bar over simulated hours with the recent mean hold time."""

    def __init__(self, hours: float, desc: str, enabled: bool):
        self.bar = None
        if enabled:
            from tqdm import tqdm
            self.bar = tqdm(total=round(hours, 3), desc=desc, unit="sim h", smoothing=0.05,
                            bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim h "
                                       "[{elapsed}<{remaining}{postfix}]")
        self.recent: list[float] = []
        self.last = 0.0

    def update(self, hours: float, hold: float) -> None:
        if self.bar is None:
            return
        self.recent = (self.recent + [hold])[-200:]
        if hours - self.last >= 0.01:
            self.bar.update(round(hours - self.last, 6))
            self.last = hours
            self.bar.set_postfix(hold=f"{np.mean(self.recent):.2f}s")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def train(cfg: TrainConfig, out_dir: str | Path | None = None, progress: bool = False,
          representations: list[Representation] | None = None,
          after_episode: Callable[[float, list[Representation]], None] | None = None
          ) -> TrainResult:
    """Train keepers for cfg.hours simulated hours; writes curve/config/checkpoints to out_dir.

    after_episode(end hours, representations) runs after every episode's learning (e.g. to
    evaluate each NEAT generation's champion on a game of its own)."""
    task = make_task(cfg)
    reps = representations or build_representations(cfg, task)
    if cfg.population_parallel:
        from keeper_agents.representations.neat_policy import NeatPolicy
        if cfg.evaluate or not all(isinstance(r, NeatPolicy) for r in reps):
            raise ValueError("population_parallel: trains neat representations only (not "
                             f"{reps[0].name}, not with evaluate)")
    n = task.n_keepers
    team = KeeperTeam([SmdpKeeper(reps[0] if cfg.shared else reps[k], learning=not cfg.evaluate)
                       for k in range(n)], cfg.shared)
    if cfg.evaluate:
        for r in reps:
            r.explore = False
    out = Path(out_dir) if out_dir is not None else None
    writer = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        resolved = resolved_config(cfg) if not cfg.init_from else {
            **dataclasses.asdict(cfg), "representation": reps[0].name,
            "params": dataclasses.asdict(reps[0].params)}  # what the checkpoints hold
        atomic_write_text(out / "config.json", json.dumps(resolved, indent=2) + "\n")
        writer = CurveWriter(out / "curve.csv")
    bar = _Progress(cfg.hours, f"{cfg.representation} {cfg.task} seed {cfg.seed}", progress)
    next_ckpt = [cfg.checkpoint_every_hours or np.inf]

    def on_episode(hours, episode, hold):
        if after_episode is not None:
            after_episode(hours, reps)
        on_episode_rows(hours, episode, hold)

    def on_episode_rows(hours, episode, hold):
        if writer is not None:
            writer.row(hours, episode, hold)
        bar.update(hours, hold)
        if out is not None and hours >= next_ckpt[0]:
            save_checkpoints(reps, out, cfg.shared)
            next_ckpt[0] += cfg.checkpoint_every_hours

    t0 = time.perf_counter()
    try:
        if cfg.population_parallel:
            from keeper_agents.neat_generations import train_generations
            res = train_generations(task, reps, cfg.hours, cfg.seed, noise=cfg.noise,
                                    after_generation=after_episode, on_episode=on_episode_rows)
            ends, holds, total = res.sim_hours, res.hold_time_s, res.total_cycles
        else:
            ends, holds, total = run_game(task, cfg.seed, cfg.noise, cfg.hours, team.decide,
                                          team.end_episode, on_episode, cfg.max_wall_s)
    finally:
        bar.close()
        if writer is not None:
            writer.close()
    wall = time.perf_counter() - t0
    if out is not None:
        save_checkpoints(reps, out, cfg.shared)
    return TrainResult(ends, holds, total, wall, reps)


def evaluate_policy(policy_name: str, task, hours: float, seed: int = 0, noise: bool = True):
    """A benchmark policy (random, always_hold, hand_coded) on the same game loop:
    (episode end hours, hold times, cycles, wall seconds)."""
    from keepaway_sim import make_policy
    policy = make_policy(policy_name, task, seed)
    t0 = time.perf_counter()
    ends, holds, total = run_game(task, seed, noise, hours, lambda k, s, r: int(policy(s)),
                                  lambda game, cycles: None)
    return ends, holds, total, time.perf_counter() - t0
