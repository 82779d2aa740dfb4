"""Task size of a Keepaway game: N keepers vs M takers on a square region centred on the origin."""

from __future__ import annotations

import re
from dataclasses import dataclass

from keepaway_sim.validation import check_number

_NAME = re.compile(r"^(\d+)v(\d+)$")


@dataclass(frozen=True)
class TaskConfig:
    """N keepers vs M takers on a region_size_m x region_size_m square centred on the origin."""

    n_keepers: int = 3
    """Keepers N (2..11: a pass needs a teammate; a team has at most 11 players)."""
    n_takers: int = 2
    """Takers M (1..11)."""
    region_size_m: float = 20.0
    """Side of the square region in metres (the framework's default is 20 m for any team size)."""
    physics: str = "v9"
    """Physics preset name (params.PHYSICS_PRESETS): "v9" (the paper's era) or "server19"."""

    def __post_init__(self) -> None:
        check_number(self.n_keepers, "n_keepers", "[2, 11]", integer=True)
        check_number(self.n_takers, "n_takers", "[1, 11]", integer=True)
        if not isinstance(self.n_keepers, int) or not isinstance(self.n_takers, int):
            object.__setattr__(self, "n_keepers", int(self.n_keepers))
            object.__setattr__(self, "n_takers", int(self.n_takers))
        # reset places the ball 4 m in from a corner; the region must fit in the 105 x 68 field
        size = check_number(self.region_size_m, "region_size_m", "[8, 68]")
        object.__setattr__(self, "region_size_m", size)
        from keepaway_sim.params import check_physics_name  # params imports this module

        check_physics_name(self.physics)

    @classmethod
    def from_name(cls, name: str, region_size_m: float = 20.0,
                  physics: str = "v9") -> "TaskConfig":
        """Parse "3v2"-style names; ValueError names the valid form."""
        match = _NAME.match(str(name).strip())
        if match is None:
            raise ValueError(f"task name must look like '3v2' (keepers 'v' takers), got {name!r}")
        try:
            return cls(int(match.group(1)), int(match.group(2)), region_size_m, physics)
        except ValueError as e:
            raise ValueError(f"task {name!r}: {e}") from None

    @property
    def name(self) -> str:
        """Short name, e.g. "3v2"."""
        return f"{self.n_keepers}v{self.n_takers}"

    @property
    def n_players(self) -> int:
        """Keepers plus takers."""
        return self.n_keepers + self.n_takers

    @property
    def n_state_vars(self) -> int:
        """Length of the state vector: 13 for 3v2, 19 for 4v3.

        The reference's order (1 + 4(n-1) + 2m entries) gives 4n + 2m - 3; its "2n+3m-2" formula
        disagrees with its own 13/19 counts, and the counts are what everything else uses.
        """
        return 4 * self.n_keepers + 2 * self.n_takers - 3

    @property
    def n_actions(self) -> int:
        """Hold plus one pass per teammate."""
        return self.n_keepers
