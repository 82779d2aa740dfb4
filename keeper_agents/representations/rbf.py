"""`rbf`: Sarsa with Gaussian radial basis features centred on the CMAC tile grid.

Per state variable and tiling, the three nearest tile centres are active with
exp(-(d / sigma)^2 / 2), d in tile widths, sigma = 0.25 (reference: keepaway.md); alpha = 0.05,
lambda = 0, epsilon = 0.01. Each (variable, tiling) interpolates its three weights (normalised).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from keeper_agents.representations import tile_coding as tc
from keeper_agents.representations.tile_widths import resolve_tile_widths
from keeper_agents.representations.tiled import Features, TiledValueRepresentation


@dataclass(frozen=True)
class RbfParams:
    """Grid RBF parameters (Keepaway RBF defaults)."""

    LIMITS: ClassVar[dict[str, str]] = {
        "n_tilings": "[1, 1024]", "tile_widths": "(0, inf)", "table_size": "[64, 2**27]",
        "alpha": "(0, 1]", "lambda_": "[0, 1)", "epsilon": "[0, 1]", "sigma": "(0, 100]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    n_tilings: int = 32
    """offset grids per variable (as the CMAC's tilings)"""
    sigma: float = 0.25
    """Gaussian width in tile widths"""
    tile_widths: tuple[float, ...] | None = None
    """one width per state variable (m, deg); None = the published widths for the task"""
    table_size: int = 2 ** 20
    """hashed weight table size"""
    alpha: float = 0.05
    """step size"""
    lambda_: float = 0.0
    """eligibility-trace decay (replacing traces)"""
    epsilon: float = 0.01
    """exploration rate"""


class Rbf(TiledValueRepresentation):
    """Sarsa(lambda) over normalised Gaussian features on offset 1-D grids."""

    name = "rbf"
    Params = RbfParams

    def __init__(self, task, params=None, seed: int = 0):
        super().__init__(task, params, seed)
        if self.params.sigma <= 0:
            raise ValueError(f"sigma must be positive, got {self.params.sigma}")
        self.tile_widths = np.array(resolve_tile_widths(task, self.params.tile_widths))
        self._n_groups = self.n_inputs * self.params.n_tilings

    def compute_features(self, state: np.ndarray) -> Features:
        idx, phi = tc.rbf_features(state, self.tile_widths, self.params.n_tilings,
                                   self.params.sigma, self.n_actions, self.params.table_size)
        return idx, phi / self._n_groups, phi
