"""Population-parallel NEAT: every genome of a generation plays at once in the batched kernel.

Generation g is evaluated on games of its own: genome j plays its `episodes_per_genome`
episodes on game (seed, g, j); keeper k of that game acts with genome j of keeper k's
population (independent learners) or of the one shared population. Fitness = the mean hold time
(s) of its episodes, as in on-line NEAT. `batched=True` steps all games together
(keepaway_sim.BatchedGames with outside actions); `batched=False` plays them one after another
on KeepawayGame: the same numbers bit for bit, the slow reference. Games that have played their
episodes idle on until the generation's last one ends; those cycles are not training time.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from keeper_agents.representations.neat_policy import CYCLE_S, NeatPolicy

CYCLES_PER_HOUR = 36_000


@dataclass(frozen=True)
class GenerationPlay:
    """The episodes of one generation: cycles[j] lists genome j's episode lengths in order."""

    generation: int
    cycles: list[list[int]]
    simulated_cycles: int
    """cycles the kernel stepped (idle games included)"""


def _networks(reps: list[NeatPolicy], n_keepers: int):
    """nets[j][k]: the network keeper k uses for genome j, and each keeper's input scale."""
    pops = [[r.population.population[key] for key in r.order] for r in reps]
    sizes = {len(p) for p in pops}
    if len(sizes) != 1:
        raise ValueError(f"populations differ in size: {sorted(sizes)}")
    per_rep = [[r.network(g) for g in pop] for r, pop in zip(reps, pops)]
    owner = [0 if len(reps) == 1 else k for k in range(n_keepers)]
    nets = [[per_rep[owner[k]][j] for k in range(n_keepers)] for j in range(sizes.pop())]
    scales = [reps[owner[k]].input_scale for k in range(n_keepers)]
    return nets, scales


def _act(net, state: np.ndarray, scale: np.ndarray) -> int:
    """NeatPolicy.act for one network: argmax of its outputs on the scaled state."""
    return int(np.argmax(net.activate((np.asarray(state) / scale).tolist())))


def play_generation(task, reps: list[NeatPolicy], seed: int, batched: bool = True,
                    noise: bool = True) -> GenerationPlay:
    """Play every genome's episodes of the current generation (no fitness assigned yet)."""
    n = task.n_keepers
    if len(reps) not in (1, n):
        raise ValueError(f"need 1 or {n} NEAT populations, got {len(reps)}")
    gen = int(reps[0].generation)
    episodes = int(reps[0].params.episodes_per_genome)
    nets, scales = _networks(reps, n)
    if not batched:
        return _play_serial(task, nets, scales, (int(seed), gen), episodes, noise, gen)
    from keepaway_sim import BatchedGames
    games = BatchedGames(task, len(nets), seed=(int(seed), gen), noise=noise, parallel=False)
    left = np.full(len(nets), episodes, dtype=np.int64)
    cycles: list[list[int]] = [[] for _ in nets]
    acts = np.full((len(nets), n), -1, dtype=np.int64)
    stepped = 0
    while left.any():
        acts.fill(-1)
        due = np.argwhere(games.deciding() & (left > 0)[:, None])
        if len(due):
            states = games.states()
            for b, k in due:
                acts[b, k] = _act(nets[b][k], states[b, k], scales[k])
        res = games.step(acts)
        stepped += len(nets)
        for b in np.flatnonzero(res.done & (left > 0)):
            cycles[b].append(int(res.episode_cycles[b]))
            left[b] -= 1
    return GenerationPlay(gen, cycles, stepped)


def _play_serial(task, nets, scales, seed: tuple, episodes: int, noise: bool,
                 gen: int) -> GenerationPlay:
    from keepaway_sim import KeepawayGame
    cycles: list[list[int]] = []
    stepped = 0
    for j, keeper_nets in enumerate(nets):
        game = KeepawayGame(task, seed=(*seed, j), noise=noise)
        mine: list[int] = []
        while len(mine) < episodes:
            actions = {k: _act(keeper_nets[k], game.state(k), scales[k])
                       for k in game.deciding_keepers()}
            res = game.step(actions or None)
            stepped += 1
            if res.done:
                mine.append(int(res.cycle))
                game.reset()
        cycles.append(mine)
    return GenerationPlay(gen, cycles, stepped)


def assign_and_advance(reps: list[NeatPolicy], play: GenerationPlay) -> None:
    """Fitness of genome j = mean hold time of its episodes (summed as NeatPolicy.end_episode
    sums them), in every population; then reproduce one generation."""
    for r in reps:
        if r.generation != play.generation:
            raise ValueError(f"population is at generation {r.generation}, the play was of "
                             f"generation {play.generation}")
        if r.fitness_scale != "online":
            r.forget_fitness()
        for key, eps in zip(r.order, play.cycles):
            total = 0.0
            for c in eps:
                total += c * CYCLE_S
            r.population.population[key].fitness = total / len(eps)
        r._advance(lambda genomes, config: None)


@dataclass
class GenerationTraining:
    """Episode end hours (training time), hold times (s), cycles counted, cycles stepped."""

    sim_hours: np.ndarray
    hold_time_s: np.ndarray
    total_cycles: int
    stepped_cycles: int
    generations: int
    wall_s: float


def train_generations(task, reps: list[NeatPolicy], hours: float, seed: int,
                      batched: bool = True, noise: bool = True,
                      after_generation: Callable[[float, list], None] | None = None,
                      on_episode: Callable[[float, int, float], None] | None = None
                      ) -> GenerationTraining:
    """Evolve for `hours` simulated hours of genome episodes, a whole generation at a time.

    Episodes count in genome order (genome 0's, then genome 1's, ...), as if the genomes took
    turns; a generation whose episodes would end past `hours` is played but neither recorded
    nor used (the population does not advance), as a turn-taking run would stop mid-generation.
    after_generation(end hours, reps) runs after each generation (e.g. a champion evaluation)."""
    budget = int(round(hours * CYCLES_PER_HOUR))
    ends: list[float] = []
    holds: list[float] = []
    counted = stepped = gens = 0
    t0 = time.perf_counter()
    for r in reps:
        if r.episodes_done or r.current:
            raise ValueError("a generation is half evaluated on-line; population-parallel "
                             "training starts at a generation boundary")
    while counted < budget:
        play = play_generation(task, reps, seed, batched, noise)
        stepped += play.simulated_cycles
        lengths = [c for eps in play.cycles for c in eps]
        if counted + sum(lengths) > budget:
            for c in lengths:  # the episodes that end within the budget, then stop
                if counted + c > budget:
                    break
                counted += c
                ends.append(counted / CYCLES_PER_HOUR)
                holds.append(0.1 * c)
                if on_episode is not None:
                    on_episode(ends[-1], len(ends) - 1, holds[-1])
            break
        for c in lengths:
            counted += c
            ends.append(counted / CYCLES_PER_HOUR)
            holds.append(0.1 * c)
            if on_episode is not None:
                on_episode(ends[-1], len(ends) - 1, holds[-1])
        assign_and_advance(reps, play)
        gens += 1
        if after_generation is not None:
            after_generation(ends[-1], reps)
    return GenerationTraining(np.array(ends), np.array(holds), counted, stepped, gens,
                              time.perf_counter() - t0)
