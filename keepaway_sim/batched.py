"""Many independent games stepped at once by one kernel call (population and multi-trial runs).

Game b of ``BatchedGames(task, B, seed=s)`` is bit-identical to ``KeepawayGame(task, seed=(s, b))``
played with the same actions and reset as soon as it ends: the same step_world kernel, the same
per-game noise stream. ``run(policy, cycles)`` plays a benchmark policy inside the kernel (no
Python per cycle), which is where the aggregate rate comes from; ``step(actions)`` lets an outside
learner choose the macro actions for all games at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from keepaway_sim import layout as L
from keepaway_sim.cycle import make_scratch, reset_game, step_world
from keepaway_sim.ffnet import NetworkTable, network_argmax
from keepaway_sim.noise import BLOCK_CYCLES, localisation_states, make_rng
from keepaway_sim.params import KeepawayParams, ServerParams, pack_params
from keepaway_sim.perception import LOC_RNG, LOC_SIZE
from keepaway_sim.policies import KERNEL_IDS, check_policy_name, kernel_action
from keepaway_sim.state_vars import state_vector_into, state_vectors_batch
from keepaway_sim.task import TaskConfig


@njit(cache=True)
def _reset_batch(pos, vel, body, ist, noise, ptr, n, m, pr, kr, wpos, wvel, wbody, wconf,
                 wphase, wloc):
    for b in range(pos.shape[0]):
        reset_game(pos[b], vel[b], body[b], ist[b], noise[b], ptr[b], n, m, pr, wpos[b],
                   wvel[b], wbody[b], wconf[b], wphase[b], wloc[b])
        ptr[b] += kr


@njit(cache=True)
def play_game(pos, vel, body, ist, noise, ptr, n, m, pr, policy_id, n_cycles, kc, kr, out_len,
              out_reason, n_out, wpos, wvel, wbody, wconf, wphase, wloc):
    """Play up to n_cycles cycles of one game under a kernel policy, resetting when it ends.

    Ended episodes go to out_len/out_reason[n_out...] while room is left. Stops early when the
    noise buffer runs low. Returns (cycles played, new n_out, new ptr).
    """
    acc, ctype, c1, c2 = make_scratch(n, m)
    actions = np.empty(n, dtype=np.int64)
    dec = L.LAST_DEC + n
    cap = noise.shape[0]
    slot = 2 + 3 * (n + m)
    for c in range(n_cycles):
        if ptr + kc + kr > cap:
            return c, n_out, ptr
        for i in range(n):
            if ist[dec + i] == 1:
                actions[i] = kernel_action(policy_id, wpos[i], i, n, m, noise[ptr + slot + i])
            else:
                actions[i] = -1
        step_world(pos, vel, body, ist, actions, noise, ptr, n, m, pr, acc, ctype, c1, c2, wpos,
                   wvel, wbody, wconf, wphase, wloc)
        ptr += kc
        if ist[L.DONE] == 1:
            if n_out < out_len.shape[0]:
                out_len[n_out] = ist[L.CYCLE]
                out_reason[n_out] = ist[L.END_REASON]
            n_out += 1
            reset_game(pos, vel, body, ist, noise, ptr, n, m, pr, wpos, wvel, wbody, wconf,
                       wphase, wloc)
            ptr += kr
    return n_cycles, n_out, ptr


@njit(cache=True)
def run_policy_serial(pos, vel, body, ist, noise, ptr, n, m, pr, policy_id, left, kc, kr,
                      out_len, out_reason, n_out, wpos, wvel, wbody, wconf, wphase, wloc):
    """play_game for every game in turn; left[b] (cycles still to play) is decremented."""
    for b in range(pos.shape[0]):
        played, n_out[b], ptr[b] = play_game(pos[b], vel[b], body[b], ist[b], noise[b], ptr[b],
                                             n, m, pr, policy_id, left[b], kc, kr, out_len[b],
                                             out_reason[b], n_out[b], wpos[b], wvel[b],
                                             wbody[b], wconf[b], wphase[b], wloc[b])
        left[b] -= played


@njit(cache=True, parallel=True)
def run_policy_parallel(pos, vel, body, ist, noise, ptr, n, m, pr, policy_id, left, kc, kr,
                        out_len, out_reason, n_out, wpos, wvel, wbody, wconf, wphase, wloc):
    """run_policy_serial with the games spread over numba's threads (results are identical)."""
    for b in prange(pos.shape[0]):
        played, nb, pb = play_game(pos[b], vel[b], body[b], ist[b], noise[b], ptr[b], n, m, pr,
                                   policy_id, left[b], kc, kr, out_len[b], out_reason[b],
                                   n_out[b], wpos[b], wvel[b], wbody[b], wconf[b], wphase[b], wloc[b])
        n_out[b] = nb
        ptr[b] = pb
        left[b] -= played


@njit(cache=True)
def play_networks_game(pos, vel, body, ist, noise, ptr, n, m, pr, kc, kr, left, nets, scales,
                       out_len, n_out, eval_start, node, act, bias, response, link_start, src,
                       weight, n_outputs, n_slots, wpos, wvel, wbody, wconf, wphase, wloc):
    """Play one game until `left` more episodes end, keeper i acting by network nets[i] on its
    state vector over scales[i] (step_batch's cycle, with argmax of the network's outputs).

    Episode lengths go to out_len[n_out...]. Stops early when the noise buffer runs low.
    Returns (episodes ended, cycles stepped, new ptr).
    """
    acc, ctype, c1, c2 = make_scratch(n, m)
    actions = np.empty(n, dtype=np.int64)
    n_in = scales.shape[1]
    sv = np.empty(n_in)
    x = np.empty(n_in)
    values = np.empty(n_slots)
    dec = L.LAST_DEC + n
    cap = noise.shape[0]
    ended = 0
    stepped = 0
    while ended < left:
        if ptr + kc + kr > cap:
            break
        for i in range(n):
            if ist[dec + i] == 1:
                state_vector_into(wpos[i], i, n, m, sv)
                for j in range(n_in):
                    x[j] = sv[j] / scales[i, j]
                actions[i] = network_argmax(nets[i], x, values, n_outputs, eval_start, node, act,
                                            bias, response, link_start, src, weight)
            else:
                actions[i] = -1
        step_world(pos, vel, body, ist, actions, noise, ptr, n, m, pr, acc, ctype, c1, c2, wpos,
                   wvel, wbody, wconf, wphase, wloc)
        ptr += kc
        stepped += 1
        if ist[L.DONE] == 1:
            out_len[n_out + ended] = ist[L.CYCLE]
            ended += 1
            reset_game(pos, vel, body, ist, noise, ptr, n, m, pr, wpos, wvel, wbody, wconf,
                       wphase, wloc)
            ptr += kr
    return ended, stepped, ptr


@njit(cache=True, parallel=True)
def run_networks_parallel(pos, vel, body, ist, noise, ptr, n, m, pr, kc, kr, games, left, nets,
                          scales, out_len, n_out, stepped, eval_start, node, act, bias, response,
                          link_start, src, weight, n_outputs, n_slots, wpos, wvel, wbody, wconf,
                          wphase, wloc):
    """play_networks_game for the listed games, spread over numba's threads (the games are
    independent: the same results with any number of threads)."""
    for t in prange(games.shape[0]):
        b = games[t]
        e, c, p = play_networks_game(pos[b], vel[b], body[b], ist[b], noise[b], ptr[b], n, m, pr,
                                     kc, kr, left[b], nets[b], scales, out_len[b], n_out[b],
                                     eval_start, node, act, bias, response, link_start, src,
                                     weight, n_outputs, n_slots, wpos[b], wvel[b], wbody[b],
                                     wconf[b], wphase[b], wloc[b])
        n_out[b] += e
        left[b] -= e
        stepped[b] += c
        ptr[b] = p


@njit(cache=True)
def step_batch(pos, vel, body, ist, noise, ptr, actions, n, m, pr, kc, kr, done, reason, length,
               final_reward, wpos, wvel, wbody, wconf, wphase, wloc):
    """One cycle of every game with the given actions (B, n); ended games are reset."""
    acc, ctype, c1, c2 = make_scratch(n, m)
    for b in range(pos.shape[0]):
        step_world(pos[b], vel[b], body[b], ist[b], actions[b], noise[b], ptr[b], n, m, pr, acc,
                   ctype, c1, c2, wpos[b], wvel[b], wbody[b], wconf[b], wphase[b], wloc[b])
        ptr[b] += kc
        done[b] = ist[b, L.DONE]
        reason[b] = ist[b, L.END_REASON]
        length[b] = ist[b, L.CYCLE]
        for i in range(n):
            last = ist[b, L.LAST_DEC + i]
            final_reward[b, i] = ist[b, L.CYCLE] - last if last >= 0 else 0
        if done[b] == 1:
            reset_game(pos[b], vel[b], body[b], ist[b], noise[b], ptr[b], n, m, pr, wpos[b],
                       wvel[b], wbody[b], wconf[b], wphase[b], wloc[b])
            ptr[b] += kr


def game_seed(seed, index: int) -> tuple:
    """Seed of game ``index`` in a batch: (seed, index), or (*seed, index) for a sequence seed."""
    bad = f"seed must be a non-negative int or a sequence of ints, got {seed!r}"
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer, tuple, list)):
        raise ValueError(bad)
    if isinstance(seed, (int, np.integer)):
        if seed < 0:
            raise ValueError(bad)
        return (int(seed), int(index))
    return (*seed, int(index))


@dataclass(frozen=True)
class BatchStep:
    """Result of BatchedGames.step for every game (B = number of games)."""

    done: np.ndarray
    """(B,) bool: the game's episode ended this cycle (the game has already been reset)."""
    end_reason: np.ndarray
    """(B,) int: layout.END_NONE / END_BALL_OUT / END_TAKEN."""
    episode_cycles: np.ndarray
    """(B,) int: length of the episode that ended (cycles), else the cycles played so far."""
    final_reward: np.ndarray
    """(B, n) int: for ended games, each keeper's final reward (0 if it never decided)."""
    defaulted: np.ndarray
    """(B, n) bool: due keepers that had no action (< 0) and got HoldBall."""


@dataclass(frozen=True)
class EpisodeRecords:
    """Episodes that ended during BatchedGames.run, by game then time."""

    game: np.ndarray
    """Game index of each episode."""
    cycles: np.ndarray
    """Duration in cycles."""
    end_reason: np.ndarray
    """layout.END_BALL_OUT or END_TAKEN."""

    @property
    def hold_time_s(self) -> np.ndarray:
        """Durations in seconds."""
        return 0.1 * self.cycles


class BatchedGames:
    """B independent Keepaway games in (B, ...) arrays; game b's seed is game_seed(seed, b)."""

    def __init__(self, task: TaskConfig | None = None, n_games: int = 64,
                 params: ServerParams | None = None, seed: int = 0, noise: bool = True,
                 behaviour: KeepawayParams | None = None, block_cycles: int = BLOCK_CYCLES,
                 parallel: bool = True, game_seeds: list | None = None):
        """game_seeds (one per game) replaces game_seed(seed, b) as game b's seed, e.g. to
        step games of several batches at once."""
        self.task = task if task is not None else TaskConfig()
        if not isinstance(n_games, (int, np.integer)) or n_games < 1:
            raise ValueError(f"n_games must be an integer >= 1, got {n_games!r}")
        if game_seeds is not None and len(game_seeds) != n_games:
            raise ValueError(f"need {n_games} game_seeds, got {len(game_seeds)}")
        seeds = ([game_seed(seed, b) for b in range(int(n_games))] if game_seeds is None else
                 list(game_seeds))
        n, m = self.task.n_keepers, self.task.n_takers
        self.n_games = int(n_games)
        self.parallel = bool(parallel)
        self._n, self._m = n, m
        self._pr = pack_params(self.task, params, behaviour, noise)
        self._behaviour = behaviour if behaviour is not None else KeepawayParams()
        self._kc, self._kr = L.game_noise_sizes(
            n, m, L.PERCEPTION_MODES[self._behaviour.perception])
        self._rngs = [make_rng(seeds[b]) for b in range(self.n_games)]
        cap = max(block_cycles, 4) * self._kc + 2 * self._kr
        self._noise = np.stack([r.random(cap) for r in self._rngs])
        self._ptr = np.zeros(self.n_games, dtype=np.int64)
        p = self.task.n_players
        self._pos = np.zeros((self.n_games, p + 1, 2))
        self._vel = np.zeros((self.n_games, p + 1, 2))
        self._body = np.zeros((self.n_games, p))
        self._ist = np.zeros((self.n_games, L.ist_size(n)), dtype=np.int64)
        self._ist[:, L.EPISODE] = -1
        self._wpos = np.zeros((self.n_games, p, p + 1, 2))
        self._wvel = np.zeros((self.n_games, p, p + 1, 2))
        self._wbody = np.zeros((self.n_games, p, p))
        self._wconf = np.zeros((self.n_games, p, p + 1))
        self._wphase = np.zeros((self.n_games, p), dtype=np.int64)
        self._wloc = np.zeros((self.n_games, p, LOC_SIZE))
        for b in range(self.n_games):
            self._wloc[b, :, LOC_RNG] = localisation_states(seeds[b], p)
        _reset_batch(self._pos, self._vel, self._body, self._ist, self._noise, self._ptr, n, m,
                     self._pr, self._kr, *self._wm, self._wloc)

    def _refill(self) -> None:
        """Shift each low buffer's unread numbers to the front and top it up from its generator."""
        cap = self._noise.shape[1]
        for b in np.nonzero(self._ptr > cap // 2)[0]:
            rest = cap - self._ptr[b]
            self._noise[b, :rest] = self._noise[b, self._ptr[b]:]
            self._noise[b, rest:] = self._rngs[b].random(cap - rest)
            self._ptr[b] = 0

    @property
    def _wm(self):
        return self._wpos, self._wvel, self._wbody, self._wconf, self._wphase

    # ---- observations ----
    def deciding(self) -> np.ndarray:
        """(B, n) bool: keepers that must choose a macro action this cycle."""
        d = L.LAST_DEC + self._n
        return self._ist[:, d:d + self._n].astype(bool)

    def states(self) -> np.ndarray:
        """(B, n, n_state_vars): every keeper's state vector (from its world model), every game."""
        out = np.empty((self.n_games, self._n, self.task.n_state_vars))
        state_vectors_batch(self._wpos, self._n, self._m, out)
        return out

    def rewards_since_decision(self) -> np.ndarray:
        """(B, n) int: cycles since each keeper's previous decision (0 if none this episode)."""
        last = self._ist[:, L.LAST_DEC:L.LAST_DEC + self._n]
        return np.where(last >= 0, self._ist[:, L.CYCLE:L.CYCLE + 1] - last, 0)

    def positions(self) -> np.ndarray:
        """(B, P+1, 2) copy of all positions (keepers, takers, ball)."""
        return self._pos.copy()

    @property
    def cycles(self) -> np.ndarray:
        """(B,) cycles played in each game's current episode."""
        return self._ist[:, L.CYCLE].copy()

    @property
    def episodes(self) -> np.ndarray:
        """(B,) index of each game's current episode."""
        return self._ist[:, L.EPISODE].copy()

    @property
    def total_cycles(self) -> int:
        """Cycles played, summed over games."""
        return int(self._ist[:, L.TOTAL_CYCLES].sum())

    # ---- stepping ----
    def step(self, actions: np.ndarray | None = None) -> BatchStep:
        """One cycle of every game; actions (B, n) int, < 0 or None = HoldBall for due keepers."""
        b, n = self.n_games, self._n
        acts = np.full((b, n), -1, dtype=np.int64) if actions is None else np.ascontiguousarray(
            actions, dtype=np.int64)
        if acts.shape != (b, n):
            raise ValueError(f"actions must have shape {(b, n)}, got {acts.shape}")
        if np.any(acts >= n):
            raise ValueError(f"actions must be in 0..{n - 1} (or < 0 for the default hold)")
        defaulted = self.deciding() & (acts < 0)
        if np.any(self._ptr + self._kc + self._kr > self._noise.shape[1]):
            self._refill()
        done = np.zeros(b, dtype=np.int64)
        reason = np.zeros(b, dtype=np.int64)
        length = np.zeros(b, dtype=np.int64)
        final = np.zeros((b, n), dtype=np.int64)
        step_batch(self._pos, self._vel, self._body, self._ist, self._noise, self._ptr, acts,
                   n, self._m, self._pr, self._kc, self._kr, done, reason, length, final,
                   *self._wm, self._wloc)
        return BatchStep(done.astype(bool), reason, length, final, defaulted)

    def play_networks(self, table: NetworkTable, nets: np.ndarray, scales: np.ndarray,
                      episodes: int) -> tuple[np.ndarray, np.ndarray]:
        """Play `episodes` more episodes of every game, keeper k of game b acting by argmax of
        network nets[b, k] of `table` on its state vector / scales[k], on numba's threads; a
        game stops being stepped once its episodes are played. Returns the episode lengths
        (B, episodes) and the cycles each game stepped (B,). Game b plays as step() with those
        actions would (and is left reset after its last episode)."""
        b, n = self.n_games, self._n
        nets = np.ascontiguousarray(nets, dtype=np.int64)
        scales = np.ascontiguousarray(scales, dtype=np.float64)
        if nets.shape != (b, n) or np.any(nets < 0) or np.any(nets >= table.n_networks):
            raise ValueError(f"nets must be ({b}, {n}) indices into the table's "
                             f"{table.n_networks} networks")
        if scales.shape != (n, self.task.n_state_vars) or table.n_inputs != scales.shape[1]:
            raise ValueError(f"need {self.task.n_state_vars}-input networks and scales of shape "
                             f"{(n, self.task.n_state_vars)}, got {table.n_inputs} and "
                             f"{scales.shape}")
        if table.n_outputs != self.task.n_actions:
            raise ValueError(f"need {self.task.n_actions} network outputs, got "
                             f"{table.n_outputs}")
        episodes = int(episodes)
        out_len = np.zeros((b, max(episodes, 0)), dtype=np.int64)
        n_out = np.zeros(b, dtype=np.int64)
        stepped = np.zeros(b, dtype=np.int64)
        left = np.full(b, max(episodes, 0), dtype=np.int64)
        while True:
            games = np.flatnonzero(left > 0)
            if not len(games):
                return out_len, stepped
            self._refill()
            run_networks_parallel(self._pos, self._vel, self._body, self._ist, self._noise,
                                  self._ptr, n, self._m, self._pr, self._kc, self._kr, games,
                                  left, nets, scales, out_len, n_out, stepped, *table.arrays,
                                  table.n_outputs, table.n_slots, *self._wm, self._wloc)

    def run(self, policy: str, n_cycles: int, max_records: int | None = None) -> EpisodeRecords:
        """Play n_cycles cycles of every game under a benchmark policy run inside the kernel.

        ``random`` draws its choice from the game's noise stream (so it differs from
        make_policy("random")); ``always_hold`` and ``hand_coded`` match the Python policies.
        Records are ordered by game, then by time; at most max_records per game are kept.
        """
        policy_id = KERNEL_IDS[check_policy_name(policy)]
        if n_cycles < 0:
            raise ValueError(f"n_cycles must be >= 0, got {n_cycles!r}")
        cap = max_records if max_records is not None else n_cycles // 5 + 2
        b = self.n_games
        out_len = np.zeros((b, cap), dtype=np.int64)
        out_reason = np.zeros((b, cap), dtype=np.int64)
        n_out = np.zeros(b, dtype=np.int64)
        left = np.full(b, int(n_cycles), dtype=np.int64)
        kernel = run_policy_parallel if self.parallel and b > 1 else run_policy_serial
        while np.any(left > 0):
            self._refill()
            kernel(self._pos, self._vel, self._body, self._ist, self._noise, self._ptr, self._n,
                   self._m, self._pr, policy_id, left, self._kc, self._kr, out_len, out_reason,
                   n_out, *self._wm, self._wloc)
        kept = np.minimum(n_out, cap)
        mask = np.arange(cap)[None, :] < kept[:, None]
        games = np.broadcast_to(np.arange(b)[:, None], (b, cap))
        return EpisodeRecords(games[mask].copy(), out_len[mask], out_reason[mask])


def run_episodes(task: TaskConfig, policy: str, n_episodes: int, seed: int = 0,
                 noise: bool = True, n_games: int = 16, params: ServerParams | None = None,
                 parallel: bool = True,
                 behaviour: KeepawayParams | None = None) -> EpisodeRecords:
    """n_episodes complete episodes of a benchmark policy: the first ceil(N/B) of each game.

    Ordered by (episode index within its game, game) and cut to n_episodes, so the sample does
    not favour short episodes.
    """
    if not isinstance(n_episodes, (int, np.integer)) or n_episodes < 1:
        raise ValueError(f"n_episodes must be an integer >= 1, got {n_episodes!r}")
    n_games = max(1, min(int(n_games), int(n_episodes)))
    games = BatchedGames(task, n_games, params=params, seed=seed, noise=noise, parallel=parallel,
                         behaviour=behaviour)
    per = -(-int(n_episodes) // n_games)
    lens: list[list[int]] = [[] for _ in range(n_games)]
    reasons: list[list[int]] = [[] for _ in range(n_games)]
    while min(len(x) for x in lens) < per:
        rec = games.run(policy, 500)
        for g, c, r in zip(rec.game, rec.cycles, rec.end_reason):
            lens[g].append(int(c))
            reasons[g].append(int(r))
    order = [(e, g) for e in range(per) for g in range(n_games)][:n_episodes]
    return EpisodeRecords(np.array([g for _, g in order]),
                          np.array([lens[g][e] for e, g in order]),
                          np.array([reasons[g][e] for e, g in order]))
