"""Typed dataclasses from user dicts (JSON, YAML, CLI): one validator for every parameter set.

Unknown, missing and mistyped keys fail naming the key; numbers must be finite and inside the
class's `LIMITS` interval (keepaway_sim.validation), strings among its `CHOICES`. Used by the
representations' and transfer methods' `Params`, the experiment scenarios and the nodes' JSON
parameters, so the same bad value fails the same way everywhere.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping
from typing import Any

from keepaway_sim.validation import check_number

ANY_NUMBER = "(-inf, inf)"


def _type_name(hint) -> str:
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type_name(a) for a in typing.get_args(hint))
    if origin is list:
        return "list"
    return "null" if hint is type(None) else getattr(hint, "__name__", str(hint))


def check_value(value, hint, where: str, within: str = ANY_NUMBER, choices=None):
    """`value` checked against the type hint `hint` and returned converted (ints and floats
    as check_number gives them, lists for tuple fields as tuples, dicts for dataclass fields
    as the dataclass); ValueError naming `where`, the value and what is valid."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        hint = next(a for a in args if a is not type(None))
        origin = typing.get_origin(hint)
    if dataclasses.is_dataclass(hint):
        return build(hint, value, where)
    if origin is tuple:
        if not isinstance(value, (tuple, list)):
            raise ValueError(f"{where}: expected a list, got {type(value).__name__} {value!r}")
        args = typing.get_args(hint)
        items = [args[0]] * len(value) if len(args) == 2 and args[1] is Ellipsis else list(args)
        if len(items) != len(value):
            raise ValueError(f"{where}: expected {len(items)} values, got {len(value)}")
        return tuple(check_value(v, h, f"{where}[{i}]", within, choices)
                     for i, (v, h) in enumerate(zip(value, items)))
    if origin is list or hint is list:
        if not isinstance(value, list):
            raise ValueError(f"{where}: expected a list, got {type(value).__name__}")
        (item,) = typing.get_args(hint) or (Any,)
        return [check_value(v, item, f"{where}[{i}]") for i, v in enumerate(value)]
    if hint is None or hint is Any:
        return value
    if hint in (int, float):
        return check_number(value, where, within, integer=hint is int)
    if hint is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{where}: expected true or false, got {type(value).__name__} "
                             f"{value!r}")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise ValueError(f"{where}: expected a string, got {type(value).__name__} {value!r}")
        if choices is not None and value not in choices:
            raise ValueError(f"{where}: must be one of {list(choices)}, got {value!r}")
        return value
    if isinstance(hint, type) and not isinstance(value, hint):
        raise ValueError(f"{where}: expected {_type_name(hint)}, got {type(value).__name__} "
                         f"{value!r}")
    return value


def check_fields(cls: type, values: Mapping[str, Any], where: str) -> dict[str, Any]:
    """Every key of `values` checked as the field of dataclass `cls` it names (`where.key` in
    errors); keys that are no field pass unchecked (callers reject them first)."""
    hints = typing.get_type_hints(cls)
    limits = getattr(cls, "LIMITS", {})
    choices = getattr(cls, "CHOICES", {})
    return {k: check_value(v, hints.get(k), f"{where}.{k}", limits.get(k, ANY_NUMBER),
                           choices.get(k))
            for k, v in values.items()}


def build(cls: type, data, where: str):
    """A dataclass from a mapping whose required fields must all be given (scenario files):
    `where.key: unknown field; valid: [...]`, `where.key: missing required field`, or the
    field's own error."""
    if not isinstance(data, dict):
        raise ValueError(f"{where}: expected a mapping, got {type(data).__name__}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ValueError(f"{where}.{unknown[0]}: unknown field; valid: {sorted(fields)}")
    kwargs = {}
    for name, f in fields.items():  # in field order: the first bad or missing one is named
        if name in data:
            kwargs.update(check_fields(cls, {name: data[name]}, where))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ValueError(f"{where}.{name}: missing required field")
    return cls(**kwargs)


def resolve_params(params_cls: type, params, where: str = "") -> Any:
    """A checked Params instance (every field defaulted: the published values) from None, an
    instance, or a mapping: `unknown parameter(s) [...] for Params; valid: [...]`, or the
    field's own error as `where.key` (default where: the class name)."""
    if params is None:
        return params_cls()
    if isinstance(params, params_cls):
        params = {f.name: getattr(params, f.name) for f in dataclasses.fields(params_cls)}
    elif not isinstance(params, Mapping):
        raise TypeError(f"params must be a {params_cls.__name__} or a mapping, "
                        f"not {type(params).__name__}")
    fields = {f.name for f in dataclasses.fields(params_cls)}
    unknown = sorted(set(params) - fields)
    if unknown:
        raise ValueError(f"unknown parameter(s) {unknown} for {params_cls.__qualname__}; "
                         f"valid: {sorted(fields)}")
    return params_cls(**check_fields(params_cls, params, where or params_cls.__qualname__))
