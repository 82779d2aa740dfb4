"""Shared helpers for the simulator tests: noise-free parameter vectors and one-cycle physics."""

import numpy as np
import pytest

from keepaway_sim import layout as L
from keepaway_sim.params import pack_params
from keepaway_sim.task import TaskConfig


@pytest.fixture
def pr_quiet():
    """Noise-free parameter vector for 3v2 on 20 x 20, collisions off."""
    from keepaway_sim.params import ServerParams

    return pack_params(TaskConfig(), ServerParams(collisions=False), noise=False)


def make_world(n_players: int):
    """Zeroed (pos, vel, body, acc, ctype, carg1, carg2, noise) for n_players plus the ball."""
    p = n_players
    return (np.zeros((p + 1, 2)), np.zeros((p + 1, 2)), np.zeros(p), np.zeros((p + 1, 2)),
            np.zeros(p, dtype=np.int64), np.zeros(p), np.zeros(p),
            np.full(L.cycle_noise_size(p, 0) + p, 0.5))


@pytest.fixture
def world():
    """Factory fixture: world(n_players) -> zeroed arrays (see make_world)."""
    return make_world
