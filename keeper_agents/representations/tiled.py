"""Shared Sarsa(lambda) machinery for linear learners over a hashed weight table.

Q(s, a) = sum_i coef_i * w[idx_i(s, a)] with coef summing to 1 (for a CMAC: the mean of the active
weights). An update adds alpha * delta * step_i to each active weight, step = coef * n_groups
(1 for a CMAC tile). This equals the published sum-of-weights CMAC with alpha / n per tile (all
weights scaled by n, identical Q-values), and it lets Complexification (Algorithm 1) fill unset
weights with the source's average and reproduce the source's Q exactly.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from keeper_agents.representations import tile_coding as tc
from keeper_agents.representations.base import ValueRepresentation
from keeper_agents.representations.tile_widths import resolve_tile_widths

Features = tuple[np.ndarray, np.ndarray, np.ndarray]  # idx (A, F), coef (F,), step (F,)
FillHook = Callable[[np.ndarray, int], float]


class TiledValueRepresentation(ValueRepresentation):
    """A linear Sarsa(lambda) learner (gamma = 1, replacing traces) over hashed features."""

    def __init__(self, task, params=None, seed: int = 0):
        super().__init__(task, params, seed)
        p = self.params
        if not 0.0 <= p.epsilon <= 1.0 or p.alpha <= 0 or not 0.0 <= p.lambda_ < 1.0:
            raise ValueError(f"need 0 <= epsilon <= 1, alpha > 0, 0 <= lambda_ < 1; got {p}")
        if p.table_size < 1 or p.n_tilings < 1:
            raise ValueError("table_size and n_tilings must be positive")
        self.weights = np.zeros(int(p.table_size), dtype=np.float64)
        self.is_set = np.zeros(int(p.table_size), dtype=np.bool_)
        self._cache: dict[bytes, list] = {}
        self._version = 0  # bumped at every weight change (invalidates cached Q-values)
        self._trace: dict[int, float] = {}
        self._fill: FillHook | None = None

    # features ---------------------------------------------------------------------------------
    def compute_features(self, state: np.ndarray):
        """(idx, coef, step) for a state, optionally + Q(s, .) under the current weights."""
        raise NotImplementedError

    def _entry(self, state: np.ndarray) -> list:
        """Cache entry [idx, coef, step, q, version] for the last two states seen (each decision
        looks at s and s'); q is valid while version equals the weights' version."""
        state = np.ascontiguousarray(state, dtype=np.float64)
        key = state.tobytes()
        e = self._cache.get(key)
        if e is None:
            if state.shape != (self.n_inputs,):
                raise ValueError(f"state must have shape ({self.n_inputs},), got {state.shape}")
            f = self.compute_features(state)
            e = [f[0], f[1], f[2], f[3], self._version] if len(f) == 4 else [*f, None, -1]
            if len(self._cache) >= 2:
                self._cache.pop(next(iter(self._cache)))
            self._cache[key] = e
        return e

    def features(self, state: np.ndarray) -> Features:
        """(idx (n_actions, F), coef (F,), step (F,)) of a state."""
        e = self._entry(state)
        return e[0], e[1], e[2]

    # Complexification support ----------------------------------------------------------------
    def active_weights(self, state: np.ndarray, action: int) -> np.ndarray:
        """Indices of the weights used to compute Q(state, action)."""
        return self.features(state)[0][action].copy()

    def unset_weights(self, state: np.ndarray, action: int) -> np.ndarray:
        """Indices among `active_weights` never learned nor set (still the default 0)."""
        idx = self.features(state)[0][action]
        return np.unique(idx[~self.is_set[idx]])

    def set_weights(self, indices: np.ndarray, values) -> None:
        """Set weights (e.g. from a source representation) and mark them set."""
        indices = np.asarray(indices, dtype=np.int64)
        self.weights[indices] = values
        self.is_set[indices] = True
        self._version += 1

    def weights_changed(self) -> None:
        """Call after writing `weights` / `is_set` directly: drops the cached Q-values."""
        self._version += 1

    def set_fill_hook(self, hook: FillHook | None) -> None:
        """hook(state, action) -> value for unset weights needed by Q(state, action) (Alg. 1)."""
        self._fill = hook

    # values and learning ------------------------------------------------------------------------
    def _q_for_action_choice(self, state: np.ndarray) -> np.ndarray:
        e = self._entry(state)
        if e[4] != self._version or self._fill is not None:
            self._fill_unset(state, e[0])
            e[3] = tc.linear_q(self.weights, e[0], e[1])
            e[4] = self._version
        return e[3]

    def _fill_unset(self, state: np.ndarray, idx: np.ndarray) -> None:
        if self._fill is not None:
            for a in range(self.n_actions):
                if tc.any_unset(self.is_set, idx[a]):
                    self.set_weights(self.unset_weights(state, a), self._fill(state, a))

    def q_values(self, state: np.ndarray) -> np.ndarray:
        return self._q_for_action_choice(state).copy()

    def _q(self, state: np.ndarray, action: int) -> float:
        """Q(state, action), from the cache when the weights have not changed since."""
        e = self._entry(state)
        if e[4] == self._version and self._fill is None:
            return float(e[3][action])
        if self._fill is not None:
            return float(self._q_for_action_choice(state)[action])
        return tc.linear_q_one(self.weights, e[0][action], e[1])

    def _add(self, idx: np.ndarray, step: np.ndarray, scale: float) -> None:
        tc.add_scaled(self.weights, self.is_set, idx, step, scale)
        self._version += 1

    def learn(self, state, action, reward, next_state, next_action) -> None:
        target = float(reward)
        if next_state is not None:
            target += self._q(next_state, next_action)
        idx, coef, step = self.features(state)
        if self.params.lambda_ == 0.0 and self._fill is None:
            tc.td_update(self.weights, self.is_set, idx[action], coef, step, self.params.alpha,
                         target)
            self._version += 1
            return
        delta = target - self._q(state, action)
        if self.params.lambda_ == 0.0:
            self._add(idx[action], step, self.params.alpha * delta)
            return
        trace = self._trace
        for i, s in zip(idx[action].tolist(), step.tolist()):
            trace[i] = max(trace.get(i, 0.0), s)  # replacing traces
        keys = np.fromiter(trace.keys(), dtype=np.int64, count=len(trace))
        vals = np.fromiter(trace.values(), dtype=np.float64, count=len(trace))
        self._add(keys, vals, self.params.alpha * delta)
        lam = self.params.lambda_
        self._trace = {k: v * lam for k, v in trace.items() if v * lam >= 0.01}
        if next_state is None:
            self._trace = {}

    def act_and_learn(self, prev_state, prev_action, reward, state) -> int:
        """Fast path of act + learn for lambda = 0 (same results, fewer Python layers)."""
        if self._fill is not None or self.params.lambda_ != 0.0:
            return super().act_and_learn(prev_state, prev_action, reward, state)
        return self._fast_act_and_learn(prev_state, prev_action, reward, state)[0]

    def act_and_learn_with_q(self, prev_state, prev_action, reward, state):
        if self._fill is not None or self.params.lambda_ != 0.0:
            return super().act_and_learn_with_q(prev_state, prev_action, reward, state)
        action, q = self._fast_act_and_learn(prev_state, prev_action, reward, state)
        return action, q.copy()

    def _fast_act_and_learn(self, prev_state, prev_action, reward, state):
        """(action, Q(state, .) it was chosen from) of act + learn; lambda = 0, no fill hook."""
        e = self._entry(state)
        if e[4] != self._version:
            e[3] = tc.linear_q(self.weights, e[0], e[1])
            e[4] = self._version
        q = e[3]
        rng = self.rng
        if self._explore and rng.random() < self.params.epsilon:
            action = int(rng.integers(self.n_actions))
        else:
            action = self.greedy(q)
        p = self._entry(prev_state)
        tc.td_update(self.weights, self.is_set, p[0][prev_action], p[1], p[2], self.params.alpha,
                     float(reward) + q[action])
        self._version += 1
        return action, q

    def update_toward(self, state, action, target) -> float:
        delta = float(target) - self._q(state, action)
        idx, _, step = self.features(state)
        self._add(idx[action], step, self.params.alpha * delta)
        return delta

    def end_episode(self, duration_cycles: int) -> None:
        self._trace = {}

    # persistence -----------------------------------------------------------------------------
    def state_arrays(self) -> dict[str, np.ndarray]:
        return {"weights": self.weights, "is_set": self.is_set}

    def state_json(self) -> dict[str, Any]:
        return {**super().state_json(), "tile_hash": tc.HASH_VERSION}

    def restore(self, arrays: dict[str, np.ndarray], state: dict[str, Any]) -> None:
        if state.get("tile_hash") != tc.HASH_VERSION:
            raise ValueError(f"weights were hashed with {state.get('tile_hash')!r}, this build "
                             f"hashes with {tc.HASH_VERSION!r}")
        if arrays["weights"].shape != self.weights.shape:
            raise ValueError("weight table size does not match table_size")
        self.weights[:] = arrays["weights"]
        self.is_set[:] = arrays["is_set"]
        self._cache.clear()
        self._version += 1
        self._restore_rng(state)


class TileCodedRepresentation(TiledValueRepresentation):
    """Hashed tile coding over groups of state variables: 1-D groups (`cmac`) or pairs
    (`cmac2d`); Q is the mean of the active tiles' weights."""

    def __init__(self, task, params=None, seed: int = 0):
        super().__init__(task, params, seed)
        self.tile_widths = np.array(resolve_tile_widths(task, self.params.tile_widths))
        self.groups = np.asarray(self.make_groups(), dtype=np.int64)
        n = self.groups.shape[0] * self.params.n_tilings
        self._coef = np.full(n, 1.0 / n)
        self._step = np.ones(n)

    def make_groups(self) -> np.ndarray:
        """The (n_groups, arity) state-variable indices tiled together."""
        raise NotImplementedError

    def compute_features(self, state: np.ndarray):
        idx, q = tc.active_tiles_q(state, self.tile_widths, self.groups, self.params.n_tilings,
                                   self.n_actions, self.params.table_size, self.weights)
        return idx, self._coef, self._step, q
