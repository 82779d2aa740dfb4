"""Seeded stream of uniforms in [0, 1) feeding the kernels, refilled in blocks from numpy.

Every cycle consumes exactly ``cycle_noise_size`` numbers and every reset ``reset_noise_size``,
whatever happens in the game, and PCG64 doubles do not depend on how the draws are chunked, so a
game's trajectory is a function of its seed alone (per-cycle API and batched runners agree).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

BLOCK_CYCLES = 512  # cycles of noise drawn per refill


def make_rng(seed: int | Sequence[int]) -> np.random.Generator:
    """numpy Generator (PCG64) for an int seed or a sequence of ints (e.g. (seed, game index))."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer, Sequence)):
        raise ValueError(f"seed must be a non-negative int or a sequence of them, got {seed!r}")
    try:
        return np.random.default_rng(seed)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"seed must be a non-negative int or a sequence of them, got {seed!r}"
                         ) from exc


LOCALISATION_STREAM = 1
"""SeedSequence spawn key of the localisation stream (KeepawayParams.wm_localisation)."""


def localisation_states(seed: int | Sequence[int], n_players: int) -> np.ndarray:
    """Initial drand48 states (ints < 2**48, as float64) of a game's players' localisation:
    a stream of its own (the game seed's SeedSequence child LOCALISATION_STREAM), so the
    particle filter's draws, however many a see needs, shift no other uniform of the game."""
    make_rng(seed)  # the same validation as the game's stream
    entropy = int(seed) if isinstance(seed, (int, np.integer)) else [int(s) for s in seed]
    words = np.random.SeedSequence(entropy, spawn_key=(LOCALISATION_STREAM,)).generate_state(
        n_players, np.uint64)
    return (words & np.uint64((1 << 48) - 1)).astype(np.float64)


class NoiseStream:
    """Uniforms buffer with a read pointer; ``take(k)`` returns (buffer, offset) for k numbers."""

    def __init__(self, rng: np.random.Generator, block: int):
        self.rng = rng
        self.block = int(block)
        self.buf = rng.random(self.block)
        self.ptr = 0

    def take(self, k: int) -> tuple[np.ndarray, int]:
        """Reserve the next k numbers; the caller reads buf[off : off + k]."""
        if self.ptr + k > self.buf.shape[0]:
            rest = self.buf[self.ptr:]
            self.buf = np.concatenate([rest, self.rng.random(self.block)])
            self.ptr = 0
        off = self.ptr
        self.ptr += k
        return self.buf, off
