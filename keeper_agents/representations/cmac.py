"""`cmac`: Sarsa with independent 1-D tilings per state variable (Stone, Sutton & Kuhlmann 2005).

Defaults are the published Keepaway values (../shared/reference/keepaway.md): 32 tilings per
variable offset by width/32, the published widths per task, 2^20 hashed weights, alpha = 0.125
over the active tiles, lambda = 0, epsilon = 0.01, replacing traces, gamma = 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keeper_agents.representations import tile_coding as tc
from keeper_agents.representations.tile_widths import resolve_tile_widths
from keeper_agents.representations.tiled import TiledValueRepresentation


@dataclass(frozen=True)
class CmacParams:
    """Independent-tiling CMAC parameters (published Keepaway defaults)."""

    n_tilings: int = 32
    """tilings per state variable, each offset by width / n_tilings"""
    tile_widths: tuple[float, ...] | None = None
    """one width per state variable (m, deg); None = the published widths for the task"""
    table_size: int = 2 ** 20
    """hashed weight table size"""
    alpha: float = 0.125
    """step size, spread over the active tiles"""
    lambda_: float = 0.0
    """eligibility-trace decay (replacing traces)"""
    epsilon: float = 0.01
    """exploration rate"""


class Cmac(TiledValueRepresentation):
    """Sarsa(lambda) over 1-D tilings of each state variable, hashed into one table."""

    name = "cmac"
    Params = CmacParams

    def __init__(self, task, params=None, seed: int = 0):
        super().__init__(task, params, seed)
        self.tile_widths = np.array(resolve_tile_widths(task, self.params.tile_widths))
        self.groups = np.arange(self.n_inputs, dtype=np.int64).reshape(-1, 1)
        n = self.groups.shape[0] * self.params.n_tilings
        self._coef = np.full(n, 1.0 / n)
        self._step = np.ones(n)

    def compute_features(self, state: np.ndarray):
        idx, q = tc.active_tiles_q(state, self.tile_widths, self.groups, self.params.n_tilings,
                                   self.n_actions, self.params.table_size, self.weights)
        return idx, self._coef, self._step, q
