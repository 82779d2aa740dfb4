"""PettingZoo ParallelEnv over the keepers (``keepaway_3v2_v0``, ``keepaway_4v3_v0``, ...).

One env step runs game cycles until some keeper must decide or the episode ends. Agents are
``keeper_0..keeper_{n-1}``; every live agent gets its state vector (itself as K1, from its own
world model) each step, but
only the due keepers' actions matter (info["deciding"]). Reward of a keeper = cycles since its
previous decision, paid when it next decides or at the episode end, so with gamma = 1 an agent's
rewards sum to the cycles from its first decision to the end (the SMDP reward of the paper).
An episode that ends before any keeper decided is skipped (it cannot be learned from).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from keepaway_sim.game import KeepawayGame
from keepaway_sim.params import KeepawayParams, ServerParams
from keepaway_sim.task import TaskConfig


def agent_id(keeper: int) -> str:
    """PettingZoo agent name of a keeper id."""
    return f"keeper_{keeper}"


class KeepawayParallelEnv(ParallelEnv):
    """Keepers as PettingZoo parallel agents over one KeepawayGame (module docstring)."""

    metadata = {"name": "keepaway_3v2_v0", "render_modes": ["rgb_array"],
                "is_parallelizable": True}

    def __init__(self, task: TaskConfig | None = None, seed: int = 0, noise: bool = True,
                 params: ServerParams | None = None, max_cycles: int | None = None,
                 render_mode: str | None = None, physics: str | None = None,
                 behaviour: KeepawayParams | None = None):
        self.task = task if task is not None else TaskConfig()
        if physics is not None:  # a preset name overrides the task's (params.PHYSICS_PRESETS)
            self.task = dataclasses.replace(self.task, physics=physics)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if max_cycles is not None and max_cycles < 1:
            raise ValueError(f"max_cycles must be >= 1 or None, got {max_cycles!r}")
        self.metadata = dict(self.metadata, name=f"keepaway_{self.task.name}_v0")
        self.render_mode = render_mode
        self.max_cycles = max_cycles
        self._seed = seed
        self._noise = noise
        self._params = params
        self._behaviour = behaviour
        self.possible_agents = [agent_id(k) for k in range(self.task.n_keepers)]
        self.agents: list[str] = []
        self.game: KeepawayGame | None = None

    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Box:
        return spaces.Box(low=0.0, high=np.inf, shape=(self.task.n_state_vars,),
                          dtype=np.float64)

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Discrete:
        return spaces.Discrete(self.task.n_actions)

    def _observe(self) -> dict[str, np.ndarray]:
        return {agent_id(k): self.game.state(k) for k in range(self.task.n_keepers)}

    def _infos(self) -> dict[str, dict]:
        due = set(self.game.deciding_keepers())
        return {agent_id(k): {"deciding": k in due, "cycle": self.game.cycle,
                              "episode": self.game.episode,
                              "end_reason": self.game.end_reason}
                for k in range(self.task.n_keepers)}

    def _truncated(self) -> bool:
        return self.max_cycles is not None and self.game.cycle >= self.max_cycles

    def _advance(self) -> None:
        """Step with no actions until a keeper must decide, the episode ends or is truncated."""
        g = self.game
        while not g.done and not g.deciding_keepers() and not self._truncated():
            g.step({})

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None or self.game is None:
            self.game = KeepawayGame(self.task, self._params,
                                     seed=self._seed if seed is None else seed,
                                     noise=self._noise, behaviour=self._behaviour)
        else:
            self.game.reset()
        while True:
            self._advance()
            if self.game.deciding_keepers() or self._truncated():
                break
            self.game.reset()  # ended before any decision: nothing to learn, skip it
        self.agents = list(self.possible_agents)
        return self._observe(), self._infos()

    def step(self, actions: dict[str, int]):
        g = self.game
        if g is None or not self.agents:
            raise RuntimeError("call reset() before step() (the episode is over or not started)")
        due = g.deciding_keepers()
        g.step({k: int(actions[agent_id(k)]) for k in due if agent_id(k) in actions})
        self._advance()
        done = g.done
        trunc = self._truncated() and not done
        due = set(g.deciding_keepers())
        rewards = {}
        for k in range(self.task.n_keepers):
            paid = done or trunc or k in due
            rewards[agent_id(k)] = float(g.reward_since_decision(k)) if paid else 0.0
        obs = self._observe()
        infos = self._infos()
        terminations = {a: done for a in self.agents}
        truncations = {a: trunc for a in self.agents}
        if done or trunc:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def render(self):
        if self.render_mode is None or self.game is None:
            return None
        from keepaway_sim.render import snapshot_image

        return snapshot_image(self.game.snapshot())

    def close(self) -> None:
        pass


def parallel_env(task: TaskConfig | None = None, seed: int = 0, noise: bool = True,
                 params: ServerParams | None = None, max_cycles: int | None = None,
                 render_mode: str | None = None,
                 physics: str | None = None,
                 behaviour: KeepawayParams | None = None) -> KeepawayParallelEnv:
    """PettingZoo parallel env for a task (default 3v2 on 20 x 20); physics: a preset name
    ("v9", "server19") overriding task.physics; behaviour.perception chooses what the players
    act on and the keepers' observations are built from (their own world models)."""
    return KeepawayParallelEnv(task, seed, noise, params, max_cycles, render_mode, physics,
                               behaviour)
