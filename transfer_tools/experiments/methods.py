"""Applies a `transfer_tools.methods.registry` transfer between a trial's source keepers and
its target.

Complexification (Algorithm 1) attaches each keeper's target to that keeper's source; the
offline methods (2a-2d and the future-work ones) train one target from the pooled tuples,
which is then copied to every keeper (each copy with its own random stream).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from keeper_agents.representations import make_representation
from keeper_agents.representations.base import Representation
from transfer_tools.experience.table import ExperienceTable


@dataclass
class Transferred:
    """Target representations (one per keeper, or one shared) and what the transfer did."""

    representations: list[Representation]
    info: dict[str, Any] = field(default_factory=dict)


def clone(rep: Representation, seed: int) -> Representation:
    """A copy of a representation's learned state with its own random stream."""
    new = make_representation(rep.name, rep.task, rep.params, seed)
    state = dict(rep.state_json())
    state.pop("rng", None)
    new.restore({k: np.array(v, copy=True) for k, v in rep.state_arrays().items()}, state)
    return new


def _info(result) -> dict[str, Any]:
    return {"n_train": int(result.n_train), "n_heldout": int(result.n_heldout),
            "offline_s": round(float(result.seconds), 3),
            **{k: float(v) for k, v in result.fit.items()}}


def apply(method: str, params: dict, sources: list[Representation],
          experience: ExperienceTable | None, target_name: str, task, target_params: dict,
          seeds: list[int]) -> Transferred:
    """Build the target (one per seed), transfer into it, return the keepers' representations."""
    from transfer_tools.methods.registry import transfer
    targets = [make_representation(target_name, task, target_params, s) for s in seeds[:1]]
    if method == "complexify":
        targets += [make_representation(target_name, task, target_params, s) for s in seeds[1:]]
        for k, t in enumerate(targets):
            src = sources[k if len(sources) == len(targets) else 0]
            transfer(method, t, None, src, params)
        return Transferred(targets)
    result = transfer(method, targets[0], experience, None, params)
    first = result.target
    return Transferred([first] + [clone(first, s) for s in seeds[1:]], _info(result))
