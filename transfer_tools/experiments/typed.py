"""Dataclasses from parsed YAML: unknown, missing and mistyped fields fail naming the field."""

from __future__ import annotations

import dataclasses
import types
import typing
from typing import Any

from keepaway_sim.validation import check_number


def _type_name(hint) -> str:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type_name(a) for a in typing.get_args(hint))
    if origin is list:
        return "list"
    return "null" if hint is type(None) else getattr(hint, "__name__", str(hint))


def _convert(value, hint, where: str, within: str = "(-inf, inf)"):
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        return _convert(value, inner[0], where, within)
    if dataclasses.is_dataclass(hint):
        return build(hint, value, where)
    if origin is list:
        (item,) = typing.get_args(hint) or (Any,)
        if not isinstance(value, list):
            raise ValueError(f"{where}: expected a list, got {type(value).__name__}")
        return [_convert(v, item, f"{where}[{i}]") for i, v in enumerate(value)]
    if hint is Any:
        return value
    if hint in (int, float):
        return check_number(value, where, within, integer=hint is int)
    if hint is list and value is not None and not isinstance(value, list):
        raise ValueError(f"{where}: expected a list, got {type(value).__name__}")
    if isinstance(hint, type) and hint is not float and not (
            isinstance(value, hint) and not (hint is int and isinstance(value, bool))):
        raise ValueError(f"{where}: expected {_type_name(hint)}, got {type(value).__name__} "
                         f"{value!r}")
    return value


def build(cls, data, where: str):
    """A dataclass from a mapping: unknown, missing and mistyped fields name the field; numbers
    must be finite and inside the class's `LIMITS` interval (keepaway_sim.validation)."""
    if not isinstance(data, dict):
        raise ValueError(f"{where}: expected a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(f"{where}.{unknown[0]}: unknown field; valid: {sorted(fields)}")
    kwargs = {}
    for name, f in fields.items():
        if name not in data:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ValueError(f"{where}.{name}: missing required field")
            continue
        kwargs[name] = _convert(data[name], hints[name], f"{where}.{name}",
                                getattr(cls, "LIMITS", {}).get(name, "(-inf, inf)"))
    return cls(**kwargs)
