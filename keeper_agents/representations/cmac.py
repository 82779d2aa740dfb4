"""`cmac`: Sarsa with independent 1-D tilings per state variable (Stone, Sutton & Kuhlmann 2005).

Defaults are the published Keepaway values (../shared/reference/keepaway.md): 32 tilings per
variable offset by width/32, the published widths per task, 2^20 hashed weights, alpha = 0.125
over the active tiles, lambda = 0, epsilon = 0.01, replacing traces, gamma = 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from keeper_agents.representations.tiled import TileCodedRepresentation


@dataclass(frozen=True)
class CmacParams:
    """Independent-tiling CMAC parameters (published Keepaway defaults)."""

    LIMITS: ClassVar[dict[str, str]] = {
        "n_tilings": "[1, 1024]", "tile_widths": "(0, inf)", "table_size": "[64, 2**27]",
        "alpha": "(0, 1]", "lambda_": "[0, 1)", "epsilon": "[0, 1]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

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


class Cmac(TileCodedRepresentation):
    """Sarsa(lambda) over 1-D tilings of each state variable, hashed into one table."""

    name = "cmac"
    Params = CmacParams

    def make_groups(self) -> np.ndarray:
        return np.arange(self.n_inputs).reshape(-1, 1)
