"""CDR encoding and decoding of ros2msg types with rosbags' public typesys (no rclpy needed).

Types are registered from a bag's own definitions (the schema text, nested types included), so
a bag is readable where its message packages are not installed. Encoding takes plain values:
dicts, lists, numpy arrays and numbers, or objects with the fields as attributes.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.base import TypesysError

from .errors import BagError

_NUMPY = {"bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8,
          "uint8": np.uint8, "int16": np.int16, "uint16": np.uint16, "int32": np.int32,
          "uint32": np.uint32, "int64": np.int64, "uint64": np.uint64, "float32": np.float32,
          "float64": np.float64}
_SCALAR = {"bool": bool, "float32": float, "float64": float, "string": str, "wstring": str}


class Codec:
    """One rosbags typestore filled with the definitions of the types it is given."""

    def __init__(self) -> None:
        self.store = get_typestore(Stores.EMPTY)
        self._defined: dict[str, str] = {}

    def define(self, type_name: str, schema: str) -> None:
        """Register `pkg/msg/Type` from its ros2msg schema text (once per type)."""
        if self._defined.get(type_name) == schema:
            return
        try:
            types = get_types_from_msg(schema, type_name)
            known = {k: v for k, v in types.items() if k not in self.store.fielddefs}
            clash = [k for k, v in types.items()
                     if k in self.store.fielddefs and self.store.fielddefs[k] != v]
            if clash:
                raise BagError(f"two different definitions of {', '.join(clash)}")
            self.store.register(known)
        except TypesysError as exc:
            raise BagError(f"bad ros2msg definition of {type_name} ({exc})") from None
        self._defined[type_name] = schema

    def decode(self, type_name: str, data: bytes | memoryview) -> Any:
        """CDR bytes -> message object (numeric arrays as numpy arrays)."""
        return self.store.deserialize_cdr(data, type_name)

    def encode(self, type_name: str, value: Any) -> bytes:
        """A message as plain values (or an object) -> CDR bytes, little endian as rclpy."""
        return bytes(self.store.serialize_cdr(self._build(type_name, value), type_name,
                                              little_endian=True))

    def _build(self, type_name: str, value: Any) -> Any:
        cls = self.store.types[type_name]
        if isinstance(value, cls):
            return value
        _, fields = self.store.fielddefs[type_name]
        get = value.get if isinstance(value, dict) else (lambda k, d=None: getattr(value, k, d))
        return cls(**{name: self._field(desc, get(name, None)) for name, desc in fields})

    def _field(self, desc: tuple, value: Any) -> Any:
        kind, detail = desc
        if kind == Nodetype.BASE:
            base = detail[0]
            if value is None:
                return "" if base in ("string", "wstring") else _SCALAR.get(base, int)(0)
            if isinstance(value, np.generic):
                value = value.item()
            return _SCALAR.get(base, int)(value)
        if kind == Nodetype.NAME:
            return self._build(detail, {} if value is None else value)
        (item_kind, item_detail), length = detail
        items = [] if value is None else value
        if item_kind == Nodetype.BASE and item_detail[0] in _NUMPY:
            arr = np.asarray(items, dtype=_NUMPY[item_detail[0]])
            return arr if kind != Nodetype.ARRAY or length == 0 else arr.reshape(length)
        return [self._field((item_kind, item_detail), v) for v in items]
