"""Representations chosen by name: `make_representation` and `load_representation`."""

from __future__ import annotations

import os

from keeper_agents.checkpoint import CheckpointError, read_checkpoint
from keeper_agents.representations.base import Representation, task_from_dict, task_to_dict
from keeper_agents.representations.cmac import Cmac
from keeper_agents.representations.cmac2d import Cmac2d
from keeper_agents.representations.neat_policy import NeatPolicy
from keeper_agents.representations.nn import NeuralNet
from keeper_agents.representations.rbf import Rbf

REGISTRY: dict[str, type[Representation]] = {
    cls.name: cls for cls in (Cmac, Cmac2d, Rbf, NeuralNet, NeatPolicy)
}


def representation_class(name: str | type[Representation]) -> type[Representation]:
    """The class registered under `name` (a class is returned as is)."""
    if isinstance(name, type) and issubclass(name, Representation):
        return name
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown representation {name!r}; valid: {sorted(REGISTRY)}") from None


def make_representation(name: str | type[Representation], task, params=None,
                        seed: int = 0) -> Representation:
    """Build a representation by name; unknown names or parameter keys list the valid ones."""
    return representation_class(name)(task, params, seed)


def load_representation(path: str | os.PathLike, task=None) -> Representation:
    """Rebuild a saved representation (CheckpointError if the file is unusable)."""
    meta, arrays = read_checkpoint(path)
    name = meta.get("name")
    if name not in REGISTRY:
        raise CheckpointError(f"{path}: unknown representation {name!r}; "
                              f"valid: {sorted(REGISTRY)}")
    if task is not None and task_to_dict(task) != meta["task"]:
        raise CheckpointError(f"{path}: saved for task {meta['task']}, not {task_to_dict(task)}")
    rep = make_representation(name, task or task_from_dict(meta["task"]), meta["params"],
                              meta.get("seed", 0))
    try:
        rep.restore(arrays, meta.get("state", {}))
    except (KeyError, ValueError, RuntimeError) as e:
        raise CheckpointError(f"{path}: checkpoint does not match {name} ({e})") from e
    return rep
