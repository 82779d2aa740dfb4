"""Representations chosen by name: `make_representation` and `load_representation`."""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator, Mapping

from keeper_agents.checkpoint import CheckpointError, read_checkpoint
from keeper_agents.representations.base import Representation, task_from_dict, task_to_dict


class LazyRegistry(Mapping):
    """name -> class, importing a plugin's module ("module:Class") on first use (torch, neat)."""

    def __init__(self, targets: dict[str, str]):
        self._targets = dict(targets)
        self._loaded: dict[str, type[Representation]] = {}

    def __getitem__(self, name: str) -> type[Representation]:
        if name not in self._loaded:
            module, _, cls_name = self._targets[name].partition(":")  # KeyError if unknown
            cls = getattr(importlib.import_module(module), cls_name)
            assert cls.name == name, (cls, name)
            self._loaded[name] = cls
        return self._loaded[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._targets)

    def __len__(self) -> int:
        return len(self._targets)


_PKG = "keeper_agents.representations"
REGISTRY: Mapping[str, type[Representation]] = LazyRegistry({
    "cmac": f"{_PKG}.cmac:Cmac",
    "cmac2d": f"{_PKG}.cmac2d:Cmac2d",
    "rbf": f"{_PKG}.rbf:Rbf",
    "nn": f"{_PKG}.nn:NeuralNet",
    "neat": f"{_PKG}.neat_policy:NeatPolicy",
})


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


def _header_fields(path, meta: dict):
    """(name, params, task dict, seed, state) of a header, each of the right JSON shape."""
    shapes = {"name": (str, "string"), "params": (dict, "object"), "task": (dict, "object"),
              "seed": (int, "integer"), "state": (dict, "object")}
    for key, (kind, label) in shapes.items():
        value = meta.get(key, 0 if key == "seed" else {} if key == "state" else None)
        if not isinstance(value, kind) or isinstance(value, bool):
            raise CheckpointError(f"{path}: checkpoint header field {key!r} must be a JSON "
                                  f"{label}, got {type(value).__name__} {str(value)[:60]!r}")
    return (meta["name"], meta["params"], meta["task"], meta.get("seed", 0),
            meta.get("state", {}))


def load_representation(path: str | os.PathLike, task=None) -> Representation:
    """Rebuild a saved representation (CheckpointError if the file is unusable)."""
    meta, arrays = read_checkpoint(path)
    name, params, saved_task, seed, state = _header_fields(path, meta)
    if name not in REGISTRY:
        raise CheckpointError(f"{path}: unknown representation {name!r}; "
                              f"valid: {sorted(REGISTRY)}")
    try:
        saved = task_from_dict(saved_task)
    except (TypeError, ValueError) as e:
        raise CheckpointError(f"{path}: checkpoint header task {str(saved_task)[:80]} is not a "
                              f"task ({str(e).splitlines()[0]})") from None
    if task is not None and task_to_dict(task) != task_to_dict(saved):
        raise CheckpointError(f"{path}: saved for task {saved_task}, not {task_to_dict(task)}")
    try:
        rep = make_representation(name, task or saved, params, seed)
    except (TypeError, ValueError) as e:
        raise CheckpointError(f"{path}: checkpoint header parameters are not valid for {name} "
                              f"({str(e).splitlines()[0]})") from None
    try:
        rep.restore(arrays, state)
    except (KeyError, ValueError, RuntimeError, TypeError, IndexError) as e:
        raise CheckpointError(f"{path}: checkpoint does not match {name} ({e})") from e
    return rep
