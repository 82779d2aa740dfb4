"""Population-parallel NEAT: every genome of a generation plays at once in the batched kernel.

Generation g is evaluated on games of its own: genome j plays its `episodes_per_genome`
episodes on game (seed, g, j // CHUNK, j % CHUNK); keeper k of that game acts with genome j of
keeper k's population (independent learners) or of the one shared population. Fitness = the
mean hold time (s) of its episodes, as in on-line NEAT. `batched=True` plays all the games
inside the kernel (keepaway_sim.BatchedGames.play_networks: the networks as flat tables, the
games on numba's threads, each game stepped only until its episodes are played), or the chunks
in `workers` processes; `batched=False` plays the games one after another on KeepawayGame: the
same numbers bit for bit, the slow reference. kernel=False keeps the older Python loop over
BatchedGames.step (a chunk's finished games idle on until its last one ends; those cycles are
not training time), the path for networks the kernel cannot play.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from keeper_agents.episode_driver import drive
from keeper_agents.representations.neat_policy import NeatPolicy
from keepaway_sim.clock import CYCLE_S, CYCLES_PER_HOUR

CHUNK = 25
"""genomes whose games are stepped together (part of the game seeds: fixed, not a tuning knob)"""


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
                    noise: bool = True, pool=None, kernel: bool = True) -> GenerationPlay:
    """Play every genome's episodes of the current generation (no fitness assigned yet).

    Batched, the networks play inside the kernel, all genomes' games in one call on numba's
    threads (kernel=False: the Python loop over BatchedGames.step, chunk by chunk, which is
    also the path for networks the kernel cannot play); `pool` (a concurrent.futures executor)
    plays the chunks in other processes instead."""
    n = task.n_keepers
    if len(reps) not in (1, n):
        raise ValueError(f"need 1 or {n} NEAT populations, got {len(reps)}")
    gen = int(reps[0].generation)
    episodes = int(reps[0].params.episodes_per_genome)
    nets, scales = _networks(reps, n)
    if batched and kernel and pool is None:
        seeds = [(int(seed), gen, j // CHUNK, j % CHUNK) for j in range(len(nets))]
        played = _play_kernel(task, nets, scales, seeds, episodes, noise)
        if played is not None:
            return GenerationPlay(gen, *played)
    jobs = [(task, nets[c:c + CHUNK], scales, (int(seed), gen, c // CHUNK), episodes, noise,
             batched, kernel) for c in range(0, len(nets), CHUNK)]
    done = pool.map(_play_chunk, jobs) if pool is not None else map(_play_chunk, jobs)
    cycles: list[list[int]] = []
    stepped = 0
    for chunk_cycles, chunk_stepped in done:
        cycles += chunk_cycles
        stepped += chunk_stepped
    return GenerationPlay(gen, cycles, stepped)


def _play_chunk(job) -> tuple[list[list[int]], int]:
    task, nets, scales, seed, episodes, noise, batched, kernel = job
    if not batched:
        return _play_serial(task, nets, scales, seed, episodes, noise)
    return _play_batched(task, nets, scales, seed, episodes, noise, kernel)


def play_networks(task, nets: list, scales: list, seed, episodes: int, noise: bool = True
                  ) -> tuple[list[list[int]], int]:
    """Game b (seed (*seed, b)) plays `episodes` episodes with keeper k acting by nets[b][k]:
    (episode lengths per game, cycles stepped). E.g. one champion on many games at once."""
    return _play_batched(task, nets, scales, tuple(seed), episodes, noise)


def _play_kernel(task, nets, scales, game_seeds: list, episodes: int, noise: bool):
    """Game b (seed game_seeds[b]) played inside the kernel with keeper k acting by nets[b][k]:
    (episode lengths per game, cycles stepped), or None if a network cannot be played there."""
    from keepaway_sim import BatchedGames
    from keeper_agents.representations.neat_batch import network_table
    index: dict[int, int] = {}
    unique = []
    for row in nets:
        for net in row:
            if id(net) not in index:
                index[id(net)] = len(unique)
                unique.append(net)
    table = network_table(unique)
    if table is None:
        return None
    ids = np.array([[index[id(net)] for net in row] for row in nets], dtype=np.int64)
    games = BatchedGames(task, len(nets), noise=noise, parallel=True, game_seeds=game_seeds)
    lengths, stepped = games.play_networks(table, ids, np.array(scales, dtype=np.float64),
                                           episodes)
    return [[int(c) for c in row] for row in lengths], int(stepped.sum())


def _play_batched(task, nets, scales, seed: tuple, episodes: int, noise: bool,
                  kernel: bool = True):
    from keepaway_sim import BatchedGames
    from keepaway_sim.batched import game_seed
    if kernel:
        played = _play_kernel(task, nets, scales, [game_seed(seed, b) for b in range(len(nets))],
                              episodes, noise)
        if played is not None:
            return played
    n = task.n_keepers
    games = BatchedGames(task, len(nets), seed=seed, noise=noise, parallel=False)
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
    return cycles, stepped


def _play_serial(task, nets, scales, seed: tuple, episodes: int, noise: bool):
    from keepaway_sim import KeepawayGame
    cycles: list[list[int]] = []
    stepped = 0
    for j, keeper_nets in enumerate(nets):
        if episodes < 1:
            cycles.append([])
            continue
        game = KeepawayGame(task, seed=(*seed, j), noise=noise)
        run = drive(game, lambda k, state, _reward, n=keeper_nets: _act(n[k], state, scales[k]),
                    lambda _game, _cycles: None, sys.maxsize,
                    lambda r: len(r.durations) >= episodes)
        stepped += run.total_cycles
        cycles.append([int(c) for c in run.durations])
    return cycles, stepped


def champion_episodes(task, reps: list[NeatPolicy], n_episodes: int, seed, n_games: int = 100,
                      noise: bool = True) -> tuple[np.ndarray, int]:
    """Hold times (s) of n_episodes greedy episodes of the champion(s) (every keeper's own
    population's, or the shared one's), min(n_games, n_episodes) games at once: the first
    ceil(N / B) episodes of each game, game by game, cut to N. Also the cycles stepped."""
    n = task.n_keepers
    champs = [r.champion() for r in reps]
    if any(c is None for c in champs):
        raise ValueError("no champion yet: a generation must complete first")
    owner = [0 if len(reps) == 1 else k for k in range(n)]
    nets = [reps[owner[k]].network(champs[owner[k]]) for k in range(n)]
    scales = [reps[owner[k]].input_scale for k in range(n)]
    b = max(1, min(int(n_games), int(n_episodes)))
    per_game = -(-int(n_episodes) // b)
    cycles, stepped = _play_batched(task, [nets] * b, scales, tuple(seed), per_game, noise)
    flat = [c for eps in cycles for c in eps][:int(n_episodes)]
    return 0.1 * np.array(flat, dtype=np.float64), stepped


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
                      on_episode: Callable[[float, int, float], None] | None = None,
                      workers: int = 1) -> GenerationTraining:
    """Evolve for `hours` simulated hours of genome episodes, a whole generation at a time.

    Episodes count in genome order (genome 0's, then genome 1's, ...), as if the genomes took
    turns; a generation whose episodes would end past `hours` is played but neither recorded
    nor used (the population does not advance), as a turn-taking run would stop mid-generation.
    after_generation(end hours, reps) runs after each generation (e.g. a champion evaluation).
    workers > 1 plays the chunks in that many processes (same numbers)."""
    if workers > 1:
        with worker_pool(int(workers)) as pool:
            return _train(task, reps, hours, seed, batched, noise, after_generation, on_episode,
                          pool)
    return _train(task, reps, hours, seed, batched, noise, after_generation, on_episode, None)


def _one_thread() -> None:
    import numba
    numba.set_num_threads(1)


def worker_pool(workers: int):
    """A process pool for play_generation's chunks: spawned, not forked (fork() after numba's
    OpenMP threads have run aborts the child), one numba thread per worker."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    return ProcessPoolExecutor(max_workers=workers, initializer=_one_thread,
                               mp_context=multiprocessing.get_context("spawn"))


def _train(task, reps, hours, seed, batched, noise, after_generation, on_episode, pool):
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
        play = play_generation(task, reps, seed, batched, noise, pool)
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
