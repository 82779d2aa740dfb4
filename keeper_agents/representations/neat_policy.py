"""`neat`: policy search with NEAT (neat-python 2.0): a population of networks, one per policy.

Inputs are the scaled state variables, one output per action, the highest output acts. Each
genome plays `episodes_per_genome` episodes and its fitness is the mean hold time (s); when the
whole population has been evaluated a generation advances, so it runs inside a keeper. The
neat-python config is generated from `NeatParams`. NEAT draws from Python's global `random`;
this module swaps in its own seeded state around every NEAT call, so runs are reproducible.
"""

from __future__ import annotations

import contextlib
import itertools
import random
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, ClassVar

import neat
import numpy as np

from keeper_agents.representations.base import Representation
from keeper_agents.representations.input_scaling import default_input_scale
from keeper_agents.representations.neat_batch import BatchNetwork
from keepaway_sim.clock import CYCLE_S

PolicyFn = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class NeatParams:
    """NEAT parameters; population 100 as in the paper, the rest neat-python's usual values."""

    LIMITS: ClassVar[dict[str, str]] = {
        "pop_size": "[2, 100000]", "episodes_per_genome": "[1, 10000]", "num_hidden": "[0, 1000]",
        "conn_add_prob": "[0, 1]", "node_add_prob": "[0, 1]", "weight_mutate_power": "[0, 100]",
        "compatibility_threshold": "(0, 1e6]", "elitism": "[0, 100000]",
        "survival_threshold": "(0, 1]", "max_stagnation": "[1, 1000000]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""
    CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {
        "activation": ("sigmoid", "tanh", "sin", "gauss", "relu", "elu", "lelu", "selu",
                       "softplus", "identity", "clamped", "inv", "log", "exp", "abs", "hat",
                       "square", "cube")}

    pop_size: int = 100
    """genomes per generation"""
    episodes_per_genome: int = 5
    """episodes each genome plays; fitness = their mean hold time (s)"""
    num_hidden: int = 0
    """hidden nodes of the initial networks"""
    activation: str = "tanh"
    """node activation function"""
    conn_add_prob: float = 0.2
    """probability of a new connection per mutation"""
    node_add_prob: float = 0.1
    """probability of a new node per mutation"""
    weight_mutate_power: float = 0.5
    """standard deviation of weight perturbations"""
    compatibility_threshold: float = 3.0
    """speciation distance threshold"""
    elitism: int = 2
    """best genomes per species copied unchanged"""
    survival_threshold: float = 0.2
    """fraction of each species allowed to reproduce"""
    max_stagnation: int = 20
    """generations without improvement before a species is removed"""


def neat_config_text(p: NeatParams, n_inputs: int, n_outputs: int) -> str:
    """The neat-python config file for these parameters."""
    return f"""[NEAT]
fitness_criterion = max
fitness_threshold = 1e12
pop_size = {p.pop_size}
reset_on_extinction = True
no_fitness_termination = True

[DefaultGenome]
num_inputs = {n_inputs}
num_outputs = {n_outputs}
num_hidden = {p.num_hidden}
feed_forward = True
initial_connection = full_direct
compatibility_disjoint_coefficient = 1.0
compatibility_weight_coefficient = 0.5
conn_add_prob = {p.conn_add_prob}
conn_delete_prob = 0.05
node_add_prob = {p.node_add_prob}
node_delete_prob = 0.02
activation_default = {p.activation}
activation_options = {p.activation}
activation_mutate_rate = 0.0
aggregation_default = sum
aggregation_options = sum
aggregation_mutate_rate = 0.0
bias_init_mean = 0.0
bias_init_stdev = 1.0
bias_max_value = 30.0
bias_min_value = -30.0
bias_mutate_power = {p.weight_mutate_power}
bias_mutate_rate = 0.7
bias_replace_rate = 0.1
response_init_mean = 1.0
response_init_stdev = 0.0
response_max_value = 30.0
response_min_value = -30.0
response_mutate_power = 0.0
response_mutate_rate = 0.0
response_replace_rate = 0.0
weight_init_mean = 0.0
weight_init_stdev = 1.0
weight_max_value = 30.0
weight_min_value = -30.0
weight_mutate_power = {p.weight_mutate_power}
weight_mutate_rate = 0.8
weight_replace_rate = 0.1
enabled_default = True
enabled_mutate_rate = 0.01

[DefaultSpeciesSet]
compatibility_threshold = {p.compatibility_threshold}

[DefaultStagnation]
species_fitness_func = max
max_stagnation = {p.max_stagnation}
species_elitism = 2

[DefaultReproduction]
elitism = {p.elitism}
survival_threshold = {p.survival_threshold}
min_species_size = 2
"""


def make_neat_config(p: NeatParams, n_inputs: int, n_outputs: int) -> neat.Config:
    """A neat.Config built from parameters (neat-python reads configs only from files)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "neat.ini"
        path.write_text(neat_config_text(p, n_inputs, n_outputs))
        return neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                           neat.DefaultStagnation, str(path))


def genome_to_json(g) -> dict[str, Any]:
    """A genome's genes as plain JSON."""
    nodes = [[k, n.bias, n.response, n.activation, n.aggregation, n.time_constant]
             for k, n in sorted(g.nodes.items())]
    conns = [[k[0], k[1], c.weight, bool(c.enabled), c.innovation]
             for k, c in sorted(g.connections.items())]
    return {"key": g.key, "fitness": g.fitness, "nodes": nodes, "connections": conns}


def genome_from_json(d: dict[str, Any]):
    """Inverse of genome_to_json."""
    g = neat.DefaultGenome(int(d["key"]))
    for k, bias, response, act, agg, tconst in d["nodes"]:
        n = neat.DefaultNodeGene(int(k))
        n.bias, n.response, n.activation, n.aggregation = bias, response, act, agg
        n.time_constant = tconst
        g.nodes[int(k)] = n
    for i, o, w, enabled, innovation in d["connections"]:
        c = neat.DefaultConnectionGene((int(i), int(o)), innovation=int(innovation))
        c.weight, c.enabled = w, bool(enabled)
        g.connections[(int(i), int(o))] = c
    g.fitness = d["fitness"]
    return g


def _py_state_from_json(s):
    return (s[0], tuple(s[1]), s[2])


class NeatPolicy(Representation):
    """On-line NEAT: genomes take turns playing; generations advance as episodes complete."""

    name = "neat"
    Params = NeatParams

    def __init__(self, task, params=None, seed: int = 0):
        super().__init__(task, params, seed)
        p = self.params
        if p.pop_size < 2 or p.episodes_per_genome < 1:
            raise ValueError(f"need pop_size >= 2 and episodes_per_genome >= 1: {p}")
        self.config = make_neat_config(p, self.n_inputs, self.n_actions)
        self.input_scale = default_input_scale(task)
        self._py_state = random.Random(self.seed).getstate()
        with self._neat_random():
            self.population = neat.Population(self.config)
        self.fitness_scale = "online"
        """what the population's fitness measures: "online" (mean hold time, s) or "offline"
        (ORT 2b's matched-action counts, until the first on-line evaluation resets it)"""
        self._start_generation()

    # NEAT's randomness, isolated ---------------------------------------------------------
    @contextlib.contextmanager
    def _neat_random(self):
        outer = random.getstate()
        random.setstate(self._py_state)
        try:
            yield
        finally:
            self._py_state = random.getstate()
            random.setstate(outer)

    # evaluation bookkeeping ----------------------------------------------------------------
    @property
    def generation(self) -> int:
        return int(self.population.generation)

    def _start_generation(self) -> None:
        self.order = sorted(self.population.population)
        self.current = 0
        self.episodes_done = 0
        self.fitness_sum = 0.0
        self._net = None

    def current_genome(self):
        return self.population.population[self.order[self.current]]

    def champion(self):
        """Best genome evaluated so far (None before the first generation completes)."""
        return self.population.best_genome

    def network(self, genome):
        return neat.nn.FeedForwardNetwork.create(genome, self.config)

    def _acting_network(self):
        if self._net is None:
            g = self.champion() if not self.explore and self.champion() else None
            self._net = self.network(g or self.current_genome())
        return self._net

    def policy(self, genome=None) -> PolicyFn:
        """states (N, n_inputs) -> actions (N,) of a genome (default: the acting one)."""
        net = self.network(genome) if genome is not None else self._acting_network()
        batch, scale = BatchNetwork(net), self.input_scale

        def act_many(states: np.ndarray) -> np.ndarray:
            x = np.atleast_2d(np.asarray(states, dtype=np.float64)) / scale
            return np.argmax(batch.activate_many(x), axis=1)
        return act_many

    def act(self, state: np.ndarray) -> int:
        out = self._acting_network().activate((np.asarray(state) / self.input_scale).tolist())
        return int(np.argmax(out))

    def _explore_changed(self) -> None:
        self._net = None  # explore False plays the champion

    def learn(self, state, action, reward, next_state, next_action) -> None:
        """Policy search learns from episode outcomes only (see end_episode)."""

    def end_episode(self, duration_cycles: int) -> None:
        if not self.explore:
            return
        if self.fitness_scale != "online":
            self.forget_fitness()
        self.fitness_sum += duration_cycles * CYCLE_S
        self.episodes_done += 1
        if self.episodes_done < self.params.episodes_per_genome:
            return
        self.current_genome().fitness = self.fitness_sum / self.episodes_done
        self.current += 1
        self.episodes_done = 0
        self.fitness_sum = 0.0
        self._net = None
        if self.current == len(self.order):
            self._advance(lambda genomes, config: None)

    def _advance(self, evaluate) -> None:
        """Evaluate (already-assigned or by `evaluate`) and reproduce one generation."""
        with self._neat_random():
            self.population.run(evaluate, 1)
        self._start_generation()

    def evolve_offline(self, fitness: Callable[[PolicyFn], float], generations: int) -> float:
        """Offline NEAT (ORT 2b): fitness(policy) for every genome, `generations` times.

        The population keeps its offline champion (for greedy play right after transfer) until
        on-line evaluation starts, which forgets the offline fitness (forget_fitness)."""
        best = -np.inf

        def evaluate(genomes, config):
            nonlocal best
            for _, g in genomes:
                g.fitness = float(fitness(self.policy(g)))
                best = max(best, g.fitness)
        for _ in range(int(generations)):
            self._advance(evaluate)
        self.fitness_scale = "offline"
        return float(best)

    def forget_fitness(self) -> None:
        """Hand-over from offline to on-line fitness: drop every fitness value, the best genome
        and the species' stagnation history, so neither champion selection nor stagnation
        compares hold times (s) with matched-action counts. The genomes and species stay."""
        pop = self.population
        pop.best_genome = None
        for g in pop.population.values():
            g.fitness = None
        for sp in pop.species.species.values():
            sp.fitness = sp.adjusted_fitness = None
            sp.fitness_history = []
            sp.last_improved = pop.generation
        self.fitness_scale = "online"
        self._net = None

    # persistence ---------------------------------------------------------------------------
    def state_arrays(self) -> dict[str, np.ndarray]:
        return {}

    def state_json(self) -> dict[str, Any]:
        pop = self.population
        best = pop.best_genome
        return {**super().state_json(), "py_random": list(self._py_state),
                "generation": pop.generation, "order": self.order, "current": self.current,
                "episodes_done": self.episodes_done, "fitness_sum": self.fitness_sum,
                "explore": self.explore, "fitness_scale": self.fitness_scale,
                "genomes": [genome_to_json(g) for _, g in sorted(pop.population.items())],
                "best": genome_to_json(best) if best is not None else None}

    def restore(self, arrays: dict[str, np.ndarray], state: dict[str, Any]) -> None:
        pop = self.population
        genomes = {int(d["key"]): genome_from_json(d) for d in state["genomes"]}
        pop.population = genomes
        pop.generation = int(state["generation"])
        pop.best_genome = genome_from_json(state["best"]) if state["best"] else None
        pop.species = self.config.species_set_type(self.config.species_set_config, pop.reporters)
        with self._neat_random():
            pop.species.speciate(self.config, genomes, pop.generation)
        pop.reproduction.genome_indexer = itertools.count(max(genomes) + 1)
        innovations = [c.innovation for g in genomes.values() for c in g.connections.values()]
        pop.reproduction.innovation_tracker.global_counter = max(innovations, default=0)
        nodes = [k for g in genomes.values() for k in g.nodes]
        self.config.genome_config.node_indexer = itertools.count(max(nodes, default=0) + 1)
        self._py_state = _py_state_from_json(state["py_random"])
        self.order = [int(k) for k in state["order"]]
        self.current = int(state["current"])
        self.episodes_done = int(state["episodes_done"])
        self.fitness_sum = float(state["fitness_sum"])
        self.explore = bool(state["explore"])
        self.fitness_scale = str(state.get("fitness_scale", "online"))
        self._restore_rng(state)
