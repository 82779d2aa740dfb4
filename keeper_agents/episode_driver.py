"""The keepers' decision protocol on the in-process simulator, written once.

Each cycle every due keeper decides from its state and the reward since its previous decision,
then the game steps one cycle; at an episode end every keeper makes its final update from its
final reward, then the next episode starts. The trainer, collect (`play`), the experiment runner
and the benchmark-policy evaluation all drive their games through `drive`; `KeeperTeam` is the
protocol for `SmdpKeeper`s (whose experience hooks fire inside decide and end_episode).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.game import KeepawayGame, StepResult


Decide = Callable[[int, np.ndarray, int], int]
"""decide(keeper, state, reward since its previous decision) -> macro action"""
EndEpisode = Callable[[KeepawayGame, int], None]
"""end_episode(game, episode length in cycles), before the next episode starts"""


def play_cycle(game: KeepawayGame, decide: Decide) -> StepResult:
    """One cycle: every keeper due this cycle decides, then the game steps."""
    return game.step({k: decide(k, game.state(k), game.reward_since_decision(k))
                      for k in game.deciding_keepers()})


class KeeperTeam:
    """SmdpKeepers as the driver's decide / end_episode; with one representation shared by
    all keepers only keeper 0 reports the episode end to it (it ends one episode, not n)."""

    def __init__(self, keepers: Sequence, shared: bool):
        self.keepers = list(keepers)
        self.shared = shared

    def decide(self, k: int, state: np.ndarray, reward: int) -> int:
        return self.keepers[k].decide(state, reward)

    def end_episode(self, game: KeepawayGame, cycles: int) -> None:
        for k, keeper in enumerate(self.keepers):
            keeper.end_episode(game.reward_since_decision(k), cycles,
                               notify=not self.shared or k == 0)


@dataclass
class Driven:
    """What `drive` played: total cycles at each episode end, each episode's length (cycles),
    and all cycles stepped (an unfinished last episode included)."""

    end_cycles: list[int] = field(default_factory=list)
    durations: list[int] = field(default_factory=list)
    total_cycles: int = 0

    @property
    def end_hours(self) -> np.ndarray:
        """Simulated hours at each episode end."""
        return np.array(self.end_cycles) / CYCLES_PER_HOUR

    @property
    def hold_time_s(self) -> np.ndarray:
        """Each episode's hold time (s)."""
        return np.array([0.1 * c for c in self.durations])


def drive(game: KeepawayGame, decide: Decide, end_episode: EndEpisode, max_cycles: int,
          after_episode: Callable[[Driven], bool] | None = None) -> Driven:
    """Play `game` for at most `max_cycles` cycles; after each episode's end (and the keepers'
    final updates), `after_episode(driven so far)` may return True to stop before the next."""
    run = Driven()
    while run.total_cycles < max_cycles:
        res = play_cycle(game, decide)
        run.total_cycles += 1
        if not res.done:
            continue
        end_episode(game, res.cycle)
        run.end_cycles.append(run.total_cycles)
        run.durations.append(res.cycle)
        if after_episode is not None and after_episode(run):
            break
        game.reset()
    return run
