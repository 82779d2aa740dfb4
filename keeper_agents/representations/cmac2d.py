"""`cmac2d`: conjunctive CMAC over pairs of state variables, Complexification's target.

Each pair (i, j) gets `n_tilings` 2-D tilings (tile = width_i x width_j, asymmetric offsets), so
the value can depend on combinations of variables; the weights are many and each is used rarely.
It shares the Sarsa rule and defaults of `cmac` and exposes its used/unset weights (Algorithm 1).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from keeper_agents.representations.tiled import TileCodedRepresentation


@dataclass(frozen=True)
class Cmac2dParams:
    """Conjunctive (pairwise) CMAC parameters; Sarsa values as in `cmac`."""

    LIMITS: ClassVar[dict[str, str]] = {
        "n_tilings": "[1, 1024]", "tile_widths": "(0, inf)", "table_size": "[64, 2**27]",
        "alpha": "(0, 1]", "lambda_": "[0, 1)", "epsilon": "[0, 1]", "pairs": "[0, 1024)"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""

    n_tilings: int = 32
    """tilings per pair of variables"""
    pairs: tuple[tuple[int, int], ...] | None = None
    """state-variable index pairs to tile together; None = all pairs"""
    tile_widths: tuple[float, ...] | None = None
    """one width per state variable (m, deg); None = the published widths for the task"""
    table_size: int = 2 ** 22
    """hashed weight table size (larger than cmac: many more distinct tiles)"""
    alpha: float = 0.125
    """step size, spread over the active tiles"""
    lambda_: float = 0.0
    """eligibility-trace decay (replacing traces)"""
    epsilon: float = 0.01
    """exploration rate"""


class Cmac2d(TileCodedRepresentation):
    """Sarsa(lambda) over 2-D tilings of chosen pairs of state variables."""

    name = "cmac2d"
    Params = Cmac2dParams

    def make_groups(self) -> np.ndarray:
        pairs = self.params.pairs
        if pairs is None:
            pairs = tuple(itertools.combinations(range(self.n_inputs), 2))
        pairs = tuple(tuple(int(v) for v in p) for p in pairs)
        bad = [p for p in pairs if len(p) != 2 or p[0] == p[1]
               or not all(0 <= v < self.n_inputs for v in p)]
        if not pairs or bad:
            raise ValueError(f"pairs must be distinct variable indices in [0, {self.n_inputs}), "
                             f"bad: {bad or 'empty'}")
        return np.array(pairs)
