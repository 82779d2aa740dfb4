"""KeepawayGame: one game driven cycle by cycle (the per-cycle API the trainer and ROS node use).

A thin shell over the kernels: the world lives in flat numpy arrays (views of two buffers,
cycle.unpack_world), ``step`` makes one call to cycle.step_packed (step_world) with this cycle's
uniforms from the game's seeded NoiseStream and nothing per player in Python. Each player's
world model (perception.py) lives beside the truth; ``state(k)`` is built from keeper k's.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from keepaway_sim import layout as L
from keepaway_sim.cycle import packed_sizes, reset_game, step_packed, unpack_world
from keepaway_sim.noise import BLOCK_CYCLES, NoiseStream, localisation_states, make_rng
from keepaway_sim.params import KeepawayParams, ServerParams, pack_params, physics_preset
from keepaway_sim.perception import (LOC_CAPACITY, LOC_EFFORT, LOC_RECOVERY, LOC_RNG,
                                     LOC_STAMINA, set_world_models)
from keepaway_sim.referee import update_control
from keepaway_sim.state_vars import state_vector, state_vector_into
from keepaway_sim.task import TaskConfig


@dataclass(frozen=True)
class StepResult:
    """Outcome of one cycle."""

    cycle: int
    """Cycles played in the episode after this step."""
    done: bool
    """True if the episode ended in this step."""
    end_reason: str | None
    """None, "ball_out" or "taken"."""
    defaulted: tuple[int, ...]
    """Due keepers that had no action and got HoldBall."""


def _step_result(cycle: int, done: bool, end_reason: str | None,
                 defaulted: tuple[int, ...], _new=object.__new__) -> StepResult:
    """StepResult(cycle, done, end_reason, defaulted), equal to the dataclass's own, without
    its frozen __init__ (four object.__setattr__ calls: a few percent of a cycle's Python)."""
    r = _new(StepResult)
    r.__dict__.update(cycle=cycle, done=done, end_reason=end_reason, defaulted=defaulted)
    return r


class KeepawayGame:
    """One Keepaway game. The constructor places episode 0; ``reset()`` starts the next one."""

    def __init__(self, task: TaskConfig | None = None, params: ServerParams | None = None,
                 seed: int | Sequence[int] = 0, noise: bool = True,
                 behaviour: KeepawayParams | None = None):
        self.task = task if task is not None else TaskConfig()
        if not isinstance(self.task, TaskConfig):
            raise TypeError(f"task must be a TaskConfig, got {type(self.task).__name__}")
        self.params = params if params is not None else physics_preset(self.task.physics)
        self.behaviour = behaviour if behaviour is not None else KeepawayParams()
        self.noise = bool(noise)
        self.seed = seed
        n, m = self.task.n_keepers, self.task.n_takers
        self._n, self._m = n, m
        self._pr = pack_params(self.task, self.params, self.behaviour, self.noise)
        self._k_cycle, self._k_reset = L.game_noise_sizes(
            n, m, L.PERCEPTION_MODES[self.behaviour.perception])
        self._stream = NoiseStream(make_rng(seed), BLOCK_CYCLES * self._k_cycle)
        nf, ni = packed_sizes(n, m)
        self._fw = np.zeros(nf)
        self._iw = np.zeros(ni, dtype=np.int64)
        (self._pos, self._vel, self._body, wpos, wvel, wbody, wconf, _, _, _, self._ist,
         self._actions, wphase, _, wloc) = unpack_world(self._fw, self._iw, n, m)
        wloc[:, LOC_RNG] = localisation_states(seed, n + m)
        self._wloc = wloc  # the localisation particles (not part of the world model's view)
        self._ist[L.EPISODE] = -1
        self._actions[:] = -1
        self._wm = (wpos, wvel, wbody, wconf, wphase)
        self._views = [wpos[k] for k in range(n)]
        self._dec = L.decide_offset(n)
        # the deciding keepers for each bit mask step_packed can return
        self._by_mask = [[i for i in range(n) if mask >> i & 1] for mask in range(1 << n)]
        self._deciding: list[int] = []
        self.reset()

    # ---- episode control ----
    def reset(self) -> None:
        """Start the next episode (placement from this game's seeded stream)."""
        buf, off = self._stream.take(self._k_reset)
        reset_game(self._pos, self._vel, self._body, self._ist, buf, off, self._n, self._m,
                   self._pr, *self._wm, self._wloc)
        self._refresh_deciding()

    def _refresh_deciding(self) -> None:
        d = self._dec
        self._deciding = self._by_mask[sum(1 << i for i in range(self._n) if self._ist[d + i])]

    def deciding_keepers(self) -> list[int]:
        """Keepers (ids 0..n-1) that must choose a macro action this cycle."""
        return list(self._deciding)

    def step(self, actions: Mapping[int, int] | None = None) -> StepResult:
        """Play one 100 ms cycle; due keepers missing from ``actions`` get HoldBall (0).

        Actions of keepers that are not due are ignored. ValueError for an action outside
        0..n-1; RuntimeError if the episode is over (call reset()).
        """
        ist = self._ist
        if ist[L.DONE]:
            raise RuntimeError("the episode is over; call reset() to start the next one")
        defaulted: tuple[int, ...] = ()
        if self._deciding:  # the kernel reads the actions of the deciding keepers only
            acts = self._actions
            actions = actions or {}
            missing = []
            for k in self._deciding:
                a = actions.get(k)
                if a is None:
                    missing.append(k)
                    acts[k] = -1
                    continue
                if not (0 <= a < self._n) or int(a) != a:
                    raise ValueError(f"action for keeper {k} must be an int in 0..{self._n - 1} "
                                     f"(0 = hold, k = pass to k-th closest), got {a!r}")
                acts[k] = int(a)
            if missing:
                defaulted = tuple(missing)
        stream = self._stream
        off = stream.ptr
        if off + self._k_cycle <= stream.buf.shape[0]:
            stream.ptr = off + self._k_cycle
            buf = stream.buf
        else:
            buf, off = stream.take(self._k_cycle)
        mask, done = step_packed(self._fw, self._iw, buf, off, self._n, self._m, self._pr)
        self._deciding = self._by_mask[mask]
        return _step_result(int(ist[L.CYCLE]), done, L.END_REASONS[ist[L.END_REASON]],
                            defaulted)

    # ---- observations ----
    def state(self, keeper: int) -> np.ndarray:
        """State vector (float64, task.n_state_vars) with ``keeper`` as K1, reference order,
        from keeper's own world model (the truth when behaviour.perception is "full")."""
        self._check_keeper(keeper)
        out = np.empty(self.task.n_state_vars)
        state_vector_into(self._views[int(keeper)], int(keeper), self._n, self._m, out)
        return out

    def true_state(self, keeper: int) -> np.ndarray:
        """State vector with ``keeper`` as K1 from the true positions (what a referee sees)."""
        self._check_keeper(keeper)
        return state_vector(self._pos, int(keeper), self._n, self._m)

    def world_model(self, player: int) -> dict:
        """Copies of player's beliefs (ids: keepers 0..n-1, takers n..n+m-1): positions and
        velocities of every object (P+1, 2; ball last), body angles (P,), confidences (P+1,)."""
        p = self.task.n_players
        if not (0 <= player < p):
            raise ValueError(f"player id must be in 0..{p - 1}, got {player!r}")
        wpos, wvel, wbody, wconf = self._wm[:4]
        return {"pos": wpos[player].copy(), "vel": wvel[player].copy(),
                "body": wbody[player].copy(), "conf": wconf[player].copy()}

    def stamina(self, player: int) -> dict:
        """Player's stamina state on the server (ServerParams.stamina; zeros while it is off):
        stamina, effort, recovery and the stamina capacity left."""
        p = self.task.n_players
        if not (0 <= player < p):
            raise ValueError(f"player id must be in 0..{p - 1}, got {player!r}")
        row = self._wloc[player]
        return {"stamina": float(row[LOC_STAMINA]), "effort": float(row[LOC_EFFORT]),
                "recovery": float(row[LOC_RECOVERY]), "capacity": float(row[LOC_CAPACITY])}

    def reward_since_decision(self, keeper: int) -> int:
        """Cycles since ``keeper``'s previous decision in this episode (0 if it has not decided).

        Valid right after the episode ended too: then it is the final reward.
        """
        self._check_keeper(keeper)
        last = self._ist[L.LAST_DEC + keeper]
        return 0 if last < 0 else int(self._ist[L.CYCLE] - last)

    def has_decided(self, keeper: int) -> bool:
        """True if ``keeper`` made a decision in this episode."""
        self._check_keeper(keeper)
        return bool(self._ist[L.LAST_DEC + keeper] >= 0)

    def _check_keeper(self, keeper: int) -> None:
        if not (0 <= keeper < self._n):
            raise ValueError(f"keeper id must be in 0..{self._n - 1}, got {keeper!r}")

    @property
    def episode(self) -> int:
        """Index of the current episode (0 = the first)."""
        return int(self._ist[L.EPISODE])

    @property
    def cycle(self) -> int:
        """Cycles played in the current episode."""
        return int(self._ist[L.CYCLE])

    @property
    def total_cycles(self) -> int:
        """Cycles played over all episodes."""
        return int(self._ist[L.TOTAL_CYCLES])

    @property
    def done(self) -> bool:
        """True once the current episode has ended."""
        return bool(self._ist[L.DONE])

    @property
    def end_reason(self) -> str | None:
        """None while playing, else "ball_out" or "taken"."""
        return L.END_REASONS[self._ist[L.END_REASON]]

    @property
    def hold_time_s(self) -> float:
        """Episode duration so far in seconds (cycles * 0.1)."""
        return 0.1 * self.cycle

    def snapshot(self) -> dict:
        """Copies of the world: positions, velocities and body angles (rad), for rendering."""
        n, m = self._n, self._m
        pos, vel, body = self._pos, self._vel, self._body
        return {
            "keepers": pos[:n].copy(), "takers": pos[n:n + m].copy(), "ball": pos[n + m].copy(),
            "keeper_vel": vel[:n].copy(), "taker_vel": vel[n:n + m].copy(),
            "ball_vel": vel[n + m].copy(),
            "keeper_body": body[:n].copy(), "taker_body": body[n:n + m].copy(),
            "cycle": self.cycle, "episode": self.episode, "done": self.done,
            "end_reason": self.end_reason, "deciding": self.deciding_keepers(),
            "passer": int(self._ist[L.PASSER]), "region_size_m": self.task.region_size_m,
        }

    def positions(self) -> np.ndarray:
        """Copy of the (P+1, 2) position array: keepers, takers, ball."""
        return self._pos.copy()

    def set_world(self, positions, velocities=None, body=None) -> None:
        """Place every object (positions (P+1, 2); velocities default 0, body angles default 0).

        For tests and scenario setup; clears the episode's pass follow-through and counters.
        """
        p = self.task.n_players
        pos = np.asarray(positions, dtype=np.float64)
        if pos.shape != (p + 1, 2):
            raise ValueError(f"positions must have shape {(p + 1, 2)}, got {pos.shape}")
        self._pos[:] = pos
        self._vel[:] = 0.0 if velocities is None else np.asarray(velocities, dtype=np.float64)
        self._body[:] = 0.0 if body is None else np.asarray(body, dtype=np.float64)
        ist = self._ist
        ist[L.TAKE_COUNT] = 0
        ist[L.PASSER] = -1
        ist[L.PASS_TARGET] = -1
        ist[L.DONE] = 0
        ist[L.END_REASON] = L.END_NONE
        update_control(self._pos, ist, self._n, self._m, self._pr)
        set_world_models(self._pos, self._vel, self._body, ist, self._n, self._m, self._pr,
                         *self._wm[:4], self._wloc)
        self._refresh_deciding()
