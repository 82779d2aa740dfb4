"""Complexification (Taylor & Stone 2007, Algorithm 1): on-line change to a richer tiling.

While the target (e.g. `cmac2d`, or a `cmac` with more/finer tilings) learns, whenever Q(s, a)
needs a target weight that is still unset, every such weight is set to the average of the source
weights W that the source uses for Q(s, a). One source weight may thus seed many target weights;
weights never needed stay unset. For a CMAC source the average of W is the source's Q(s, a), so
the target starts out reproducing the source exactly wherever its weights are fresh.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from keeper_agents.representations import make_representation
from keeper_agents.representations.tiled import TiledValueRepresentation
from transfer_tools.errors import TransferError


@dataclass(frozen=True)
class ComplexificationParams:
    """How unset target weights are filled."""

    rule: str = "average"  # average: mean of the source weights W (Alg. 1); q: source Q(s, a)


def _check(source, target) -> None:
    for role, rep in (("source", source), ("target", target)):
        if not isinstance(rep, TiledValueRepresentation):
            raise TransferError(f"Complexification needs tile-coded value learners (cmac, "
                                f"cmac2d, rbf); {role} is {rep.name!r}")
    if (source.n_inputs, source.n_actions) != (target.n_inputs, target.n_actions):
        raise TransferError(f"source ({source.n_inputs} inputs, {source.n_actions} actions) and "
                            f"target ({target.n_inputs}, {target.n_actions}) differ in task")


def fill_value(source: TiledValueRepresentation, rule: str = "average"):
    """hook(state, action) -> value for the target's unset weights (Algorithm 1, steps 4-5)."""
    if rule == "average":
        return lambda state, action: float(
            np.mean(source.weights[source.active_weights(state, action)]))
    if rule == "q":
        return lambda state, action: float(source.q_values(state)[action])
    raise TransferError(f"unknown Complexification rule {rule!r}; valid: ['average', 'q']")


def complexify(source: TiledValueRepresentation, target: TiledValueRepresentation,
               params: ComplexificationParams | None = None) -> TiledValueRepresentation:
    """Attach `source` to `target` so unset weights are filled on first use; returns target."""
    _check(source, target)
    target.set_fill_hook(fill_value(source, (params or ComplexificationParams()).rule))
    return target


def detach(target: TiledValueRepresentation) -> None:
    """Stop filling from the source (e.g. before saving, or once the source is discarded)."""
    target.set_fill_hook(None)


def complexified(source: TiledValueRepresentation, name: str = "cmac2d", params=None,
                 seed: int = 0, rule: str = "average") -> TiledValueRepresentation:
    """A fresh target representation `name` attached to `source`."""
    target = make_representation(name, source.task, params, seed)
    return complexify(source, target, ComplexificationParams(rule))


def prefill(target: TiledValueRepresentation, states: np.ndarray) -> int:
    """Query Q at recorded states so their weights get filled now; returns weights set."""
    before = int(target.is_set.sum())
    for state in np.asarray(states, dtype=np.float64):
        if np.isfinite(state).all():
            target.q_values(state)
    return int(target.is_set.sum()) - before
