"""Shared fixtures for the learner tests: the 3v2 task and deterministic synthetic states."""

import numpy as np
import pytest

from keepaway_sim import TaskConfig


@pytest.fixture
def task():
    return TaskConfig(3, 2, 20.0)


@pytest.fixture
def states():
    """200 plausible 3v2 state vectors (distances 0-20 m, angles 0-180 deg), fixed seed."""
    rng = np.random.default_rng(1234)
    s = rng.uniform(0.0, 20.0, size=(200, 13))
    s[:, 11:] = rng.uniform(0.0, 180.0, size=(200, 2))
    return s
