"""Keepers acting on the in-process simulator: collect experience tuples, measure hold times.

Each keeper is an `SmdpKeeper` around a representation (as in the keeper node); a benchmark
policy (`random`, `always_hold`, `hand_coded`) is wrapped as a non-learning representation.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from keeper_agents.episode_driver import Driven, KeeperTeam, drive
from keeper_agents.representations.base import Representation
from keeper_agents.smdp_keeper import SmdpKeeper
from keepaway_sim import KeepawayGame, TaskConfig, make_policy
from transfer_tools.experience.table import ExperienceTable

CYCLE_NS = 100_000_000  # one 100 ms cycle


@dataclass(frozen=True)
class _NoParams:
    """A fixed policy has no parameters."""


class FixedPolicy(Representation):
    """A benchmark policy of keepaway_sim acting through the Representation interface."""

    Params = _NoParams

    def __init__(self, task, policy: str, seed: int = 0):
        super().__init__(task, None, seed)
        self.name = policy
        self._policy = make_policy(policy, task, seed)

    def act(self, state: np.ndarray) -> int:
        return int(self._policy(state))

    def learn(self, state, action, reward, next_state, next_action) -> None:
        """Fixed: nothing to learn."""

    def state_arrays(self) -> dict[str, np.ndarray]:
        return {}

    def restore(self, arrays: dict[str, np.ndarray], state: dict[str, Any]) -> None:
        """Nothing to restore."""


class _Recorder:
    """Collects experience rows as the keepers' hooks fire."""

    def __init__(self, task: TaskConfig):
        self.task = task
        self.rows: list[tuple] = []

    def hook(self, game: KeepawayGame, agent: str, rep_name: Callable[[], str]):
        def on_experience(state, action, reward, q_values, terminal):
            q = np.full(self.task.n_actions, np.nan) if q_values is None else q_values
            self.rows.append((agent, game.episode, game.cycle, game.total_cycles * CYCLE_NS,
                              state, -1 if terminal else action, reward, terminal, q,
                              np.nan if terminal or q_values is None else q_values[action],
                              rep_name()))
        return on_experience

    def table(self) -> ExperienceTable:
        n_vars = self.task.n_state_vars
        cols = list(zip(*self.rows)) if self.rows else [()] * 11
        state = np.array([np.full(n_vars, np.nan) if s is None else s for s in cols[4]],
                         dtype=np.float64).reshape(-1, n_vars)
        return ExperienceTable(
            agent=np.array(cols[0], dtype=str), episode=np.array(cols[1], dtype=np.int64),
            cycle=np.array(cols[2], dtype=np.int64), stamp_ns=np.array(cols[3], dtype=np.int64),
            state=state, action=np.array(cols[5], dtype=np.int64),
            reward=np.array(cols[6], dtype=np.int64), terminal=np.array(cols[7], dtype=bool),
            q_values=np.array(cols[8], dtype=np.float64).reshape(-1, self.task.n_actions),
            q_chosen=np.array(cols[9], dtype=np.float64), task=self.task.name,
            num_keepers=self.task.n_keepers, num_takers=self.task.n_takers,
            region_size_m=float(self.task.region_size_m),
            representation=np.array(cols[10], dtype=str))


@dataclass
class PlayResult:
    """Hold times (s) of the finished episodes, the experience recorded, cycles simulated."""

    hold_time_s: np.ndarray
    experience: ExperienceTable | None
    total_cycles: int


def play(task: TaskConfig, representations: list[Representation], seed: int = 0,
         episodes: int | None = None, rows: int | None = None, learning: bool = False,
         record: bool = False, record_agents: list[str] | None = None,
         noise: bool = True, max_cycles: int = 10_000_000) -> PlayResult:
    """Play until `episodes` episodes, or until the first episode end with at least `rows`
    experience rows recorded (then the last `rows` are kept).

    A row is one experience tuple as the recorder writes it: one per decision plus one terminal
    row per recorded agent and episode (ExperienceTable.decisions tells them apart), so `rows`
    rows hold fewer than `rows` decisions. One representation per keeper, or a single one shared
    by all; `learning` turns on the on-line updates; `record` keeps every keeper's (or
    `record_agents`') experience. The keepers act through keeper_agents.episode_driver.
    """
    if episodes is None and rows is None:
        raise ValueError("play needs episodes or rows")
    n = task.n_keepers
    if len(representations) not in (1, n):
        raise ValueError(f"need 1 or {n} representations, got {len(representations)}")
    agents = [f"keeper_{k}" for k in range(n)]
    unknown = sorted(set(record_agents or ()) - set(agents))
    if record and unknown:  # nothing would ever be recorded: the loop would not end
        raise ValueError(f"no such agent(s) {unknown} in {task.name}; valid: {agents}")
    game = KeepawayGame(task, seed=seed, noise=noise)
    recorder = _Recorder(task) if record else None
    keepers = []
    for k in range(n):
        rep = representations[k if len(representations) == n else 0]
        keeper = SmdpKeeper(rep, learning=learning)
        agent = f"keeper_{k}"
        if recorder is not None and (record_agents is None or agent in record_agents):
            keeper.on_experience = recorder.hook(game, agent,
                                                 lambda kp=keeper: kp.representation.name)
        keepers.append(keeper)
    team = KeeperTeam(keepers, shared=len(representations) == 1)

    def enough(run: Driven) -> bool:
        if episodes is not None and len(run.durations) >= episodes:
            return True
        return rows is not None and recorder is not None and len(recorder.rows) >= rows

    run = drive(game, team.decide, team.end_episode, max_cycles, enough)
    table = recorder.table() if recorder is not None else None
    if table is not None and rows is not None and len(table) > rows:
        table = table.select(np.arange(len(table) - rows, len(table)))
    return PlayResult(run.hold_time_s, table, run.total_cycles)


def hold_time(task: TaskConfig, representations: list[Representation], episodes: int,
              seed: int = 0) -> float:
    """Mean hold time (s) over `episodes` greedy, non-learning episodes."""
    previous = [r.explore for r in representations]
    for r in representations:
        r.explore = False
    try:
        return float(play(task, representations, seed=seed, episodes=episodes).hold_time_s.mean())
    finally:
        for r, e in zip(representations, previous):
            r.explore = e
