"""Input scaling for network learners: each state variable divided by a scale of its own."""

from __future__ import annotations

import numpy as np


def default_input_scale(task) -> np.ndarray:
    """Per-variable scale: region size for distances, 180 for angles (inputs then ~[0, 1.5])."""
    n_angles = task.n_keepers - 1
    scale = np.full(task.n_state_vars, float(task.region_size_m))
    scale[-n_angles:] = 180.0
    return scale
