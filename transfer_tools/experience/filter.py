"""Which experience tuples a transfer uses: episodes first..last (inclusive), then the last N.

One filter for the transfer CLI (`read_experience`) and the offline keeper node, which receives
the same tuples as messages: both select the same tuples in the same order.
"""
from __future__ import annotations

from typing import Sequence, TypeVar

from transfer_tools.errors import TransferError

M = TypeVar("M")


def select_tuples(messages: Sequence[M], episodes: tuple[int, int] | None = None,
                  last: int | None = None) -> list[M]:
    """Experience messages (anything with `.episode`) of episodes `episodes` (inclusive), then
    the last `last` of those, in their order; TransferError for last < 1."""
    chosen = list(messages)
    if episodes is not None:
        lo, hi = episodes
        chosen = [m for m in chosen if lo <= m.episode <= hi]
    if last is not None:
        if last < 1:
            raise TransferError(f"last must be >= 1, got {last}")
        chosen = chosen[-int(last):]
    return chosen
