"""What a transfer returns: the target, its fit on training and held-out tuples, the time."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

# progress(step, total, info): called after each pass or generation of offline training
Progress = Callable[[int, int, dict], None]


@dataclass
class TransferResult:
    """A transferred target representation and how well it fits the recorded experience."""

    method: str
    target: Any  # the target Representation, ready for on-line learning
    n_train: int  # training examples (value targets or (s, a) pairs)
    n_heldout: int  # held-out examples
    fit: dict[str, float] = field(default_factory=dict)  # e.g. heldout_rmse, heldout_agreement
    seconds: float = 0.0  # wall time of the offline training

    def summary(self) -> str:
        """One line for the CLI."""
        fit = ", ".join(f"{k} {v:.4g}" for k, v in self.fit.items())
        return (f"{self.method}: {self.target.name} trained on {self.n_train} examples "
                f"({self.n_heldout} held out) in {self.seconds:.1f} s; {fit}")
