"""A node's settings as declared ROS 2 parameters, made from its config dataclass.

Every field of the dataclass becomes a parameter with a descriptor: type, description (the
field's docstring), range, read_only unless the node says the field may change at run time.
Precedence: an explicit command-line flag, else a ROS parameter (`--ros-args -p name:=value` or
`--params-file`), else the dataclass default; the declared parameter then holds the value in use.
A run-time change passes the descriptor (type, range, read_only), then finiteness, choices and
the node's own check, then is applied by the node's handler; a rejected change keeps the old
value and says why. ROS has no null and no typed empty array: optional fields map None to a
stated value, tuples of strings to one space-separated string, dicts to a JSON string.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import json
import math
import textwrap
import typing
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Rule:
    """How one config field is exposed as a parameter (beyond its type and docstring)."""

    lo: float | None = None
    """lowest allowed value (numbers)"""
    hi: float | None = None
    """highest allowed value (numbers)"""
    changeable: bool = False
    """may change while the node runs (else read_only)"""
    choices: tuple[str, ...] = ()
    """allowed strings"""
    none: Any = None
    """the parameter value that stands for None (optional fields)"""
    note: str = ""
    """appended to the description (e.g. what 0 means)"""


INT_MAX = 2**63 - 1
FLOAT_MAX = 1.7976931348623157e308


def field_docs(cls) -> dict[str, str]:
    """The attribute docstrings of a dataclass and its dataclass bases, by field name."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if not dataclasses.is_dataclass(klass):
            continue
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(klass)))
        except (OSError, TypeError, SyntaxError):
            continue
        body = tree.body[0].body if tree.body and isinstance(tree.body[0], ast.ClassDef) else []
        for a, b in zip(body, body[1:]):
            if (isinstance(a, ast.AnnAssign) and isinstance(a.target, ast.Name)
                    and isinstance(b, ast.Expr) and isinstance(b.value, ast.Constant)
                    and isinstance(b.value.value, str)):
                docs[a.target.id] = " ".join(b.value.value.split())
    return docs


# ---- value conversion: dataclass value <-> ROS parameter value ---------------------------------
BOOL, INT, FLOAT, STR, WORDS, JSON, RANGE, STRS = ("bool", "int", "float", "str", "words", "json",
                                                  "range", "strs")


def kind_of(hint) -> tuple[str, bool]:
    """(conversion kind, optional) of a field's type hint."""
    args = typing.get_args(hint)
    optional = type(None) in args
    if optional:
        rest = [a for a in args if a is not type(None)]
        hint = rest[0]
        args = typing.get_args(hint)
    origin = typing.get_origin(hint) or hint
    if hint is bool:
        return BOOL, optional
    if hint is int:
        return INT, optional
    if hint is float:
        return FLOAT, optional
    if hint is str:
        return STR, optional
    if origin in (dict,):
        return JSON, optional
    if origin is tuple and args and args[-1] is Ellipsis and args[0] is str:
        return WORDS, optional
    if origin is tuple and args == (int, int):
        return RANGE, optional
    raise TypeError(f"no ROS parameter type for {hint!r}")


def ros_type(kind: str):
    from rcl_interfaces.msg import ParameterType as P
    return {BOOL: P.PARAMETER_BOOL, INT: P.PARAMETER_INTEGER, FLOAT: P.PARAMETER_DOUBLE,
            STRS: P.PARAMETER_STRING_ARRAY}.get(kind, P.PARAMETER_STRING)


def to_ros(value, kind: str, rule: Rule):
    """A dataclass value as the ROS parameter value."""
    if value is None:
        return rule.none if rule.none is not None else ""  # JSON, WORDS, RANGE: ""
    if kind == FLOAT:
        return float(value)
    if kind == INT:
        return int(value)
    if kind == JSON:
        return json.dumps(value, sort_keys=True) if value else ""
    if kind == WORDS:
        return " ".join(value)
    if kind == RANGE:
        return f"{value[0]}:{value[1]}"
    if kind == STRS:
        return list(value)
    return value


def from_ros(value, kind: str, rule: Rule, optional: bool):
    """A ROS parameter value as the dataclass value; ValueError saying what is wrong."""
    if optional and rule.none is not None and value == rule.none:
        return None
    if kind == FLOAT:
        if not math.isfinite(value):
            raise ValueError(f"must be finite, got {value}")
        return float(value)
    if kind == JSON:
        if not value.strip():
            return None if optional else {}
        try:
            out = json.loads(value)
        except json.JSONDecodeError as e:
            raise ValueError(f"must be a JSON object: {e}") from None
        if not isinstance(out, dict):
            raise ValueError(f"must be a JSON object, got {type(out).__name__}")
        return out
    if kind == WORDS:
        return tuple(value.replace(",", " ").split())
    if kind == RANGE:
        if not value.strip():
            return None
        a, sep, b = value.partition(":")
        try:
            lo, hi = int(a), int(b)
        except ValueError:
            raise ValueError(f"must be FIRST:LAST (integers), got {value!r}") from None
        if not sep or lo < 0 or hi < lo:
            raise ValueError(f"must be FIRST:LAST with 0 <= FIRST <= LAST, got {value!r}")
        return (lo, hi)
    if kind == STRS:
        return tuple(value)
    return value


# ---- declaring --------------------------------------------------------------------------------
@dataclass(frozen=True)
class Field:
    name: str
    kind: str
    optional: bool
    rule: Rule
    description: str


def fields_of(cls, rules: dict[str, Rule], kinds: dict[str, str] | None = None) -> list[Field]:
    """The parameter view of every field of the config dataclass `cls`."""
    hints = typing.get_type_hints(cls)
    docs = field_docs(cls)
    out = []
    for f in dataclasses.fields(cls):
        kind, optional = kind_of(hints[f.name])
        kind = (kinds or {}).get(f.name, kind)
        rule = rules.get(f.name, Rule())
        text = docs.get(f.name, f.name)
        if kind == WORDS:
            text += " (space-separated; \"\" = none)"
        elif kind == RANGE:
            text += " (FIRST:LAST; \"\" = all)"
        elif kind == JSON:
            text += " (JSON object; \"\" = {})"
        if rule.note:
            text += f" ({rule.note})"
        out.append(Field(f.name, kind, optional, rule, text))
    return out


def descriptor(field: Field):
    """The ParameterDescriptor of a field: type, description, range, choices, read_only."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    r = field.rule
    d = ParameterDescriptor(name=field.name, type=ros_type(field.kind),
                            description=field.description, read_only=not r.changeable)
    if field.kind == FLOAT and (r.lo is not None or r.hi is not None):
        d.floating_point_range = [FloatingPointRange(
            from_value=float(-FLOAT_MAX if r.lo is None else r.lo),
            to_value=float(FLOAT_MAX if r.hi is None else r.hi), step=0.0)]
    elif field.kind == INT and (r.lo is not None or r.hi is not None):
        d.integer_range = [IntegerRange(from_value=int(-INT_MAX if r.lo is None else r.lo),
                                        to_value=int(INT_MAX if r.hi is None else r.hi), step=0)]
    if r.choices:
        d.additional_constraints = "one of: " + ", ".join(r.choices)
    if not r.changeable:
        d.additional_constraints = (d.additional_constraints + "; " if d.additional_constraints
                                    else "") + "read-only: fixed when the node starts"
    return d


class ConfigError(ValueError):
    """A setting that cannot be used (from a flag, a parameter file or -p)."""


class NodeParams:
    """Declares a config dataclass's fields as parameters of a node and keeps them true.

    `config` is the config in use. `handle(name, apply)` makes a changeable field's change
    take effect (apply(new_config) runs after the change was accepted); `check(config)` raises
    ValueError for combinations that cannot be used (at start and for every change)."""

    def __init__(self, node, cls, rules: dict[str, Rule], explicit: dict[str, Any],
                 check: Callable[[Any], None] | None = None,
                 kinds: dict[str, str] | None = None, defaults: dict[str, Any] | None = None):
        from rclpy.exceptions import (InvalidParameterTypeException,
                                      InvalidParameterValueException)
        self.node, self.cls, self.check = node, cls, check
        self.fields = {f.name: f for f in fields_of(cls, rules, kinds)}
        self.handlers: dict[str, Callable[[Any], None]] = {}
        self.validators: dict[str, Callable[[Any], None]] = {}
        self._pending = None
        self._reporting = False
        base = {**dataclasses.asdict(cls()), **(defaults or {})}  # defaults: resolved ones
        values = {}
        for name, f in self.fields.items():
            given = name in explicit
            value = to_ros(explicit[name] if given else base[name], f.kind, f.rule)
            try:
                p = node.declare_parameter(name, value, descriptor(f), ignore_override=given)
            except InvalidParameterTypeException as e:
                raise ConfigError(f"parameter {name}: wrong type ({e}); "
                                  f"{f.kind} expected") from None
            except InvalidParameterValueException as e:
                raise ConfigError(f"{name} must be {range_text(f.rule)} ({_reason(e)})") \
                    from None
            try:
                values[name] = self._value(f, p.value)
            except ValueError as e:
                raise ConfigError(f"parameter {name}: {e}") from None
        try:
            self.config = cls(**values)
        except (TypeError, ValueError) as e:
            raise ConfigError(str(e)) from None
        if check is not None:
            try:
                check(self.config)
            except (ValueError, OSError) as e:
                raise ConfigError(str(e).splitlines()[0] if str(e) else repr(e)) from None
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._post_set)

    def _value(self, f: Field, value):
        out = from_ros(value, f.kind, f.rule, f.optional)
        if f.rule.choices and out not in f.rule.choices:
            raise ValueError(f"must be one of {', '.join(f.rule.choices)}, got {out!r}")
        return out

    def handle(self, name: str, apply: Callable[[Any], None],
               validate: Callable[[Any], None] | None = None) -> None:
        """Run apply(new_config) when `name` changed (the field must be changeable); before,
        validate(new_config) may reject the change with a ValueError saying why."""
        assert self.fields[name].rule.changeable, f"{name} is read-only"
        self.handlers[name] = apply
        if validate is not None:
            self.validators[name] = validate

    def report(self, **values) -> None:
        """Make parameters say what the node now does (e.g. after a swap done by a service):
        no check, no handler runs."""
        from rclpy.parameter import Parameter
        self._reporting = True
        try:
            self.node.set_parameters([Parameter(k, value=to_ros(v, self.fields[k].kind,
                                                                 self.fields[k].rule))
                                      for k, v in values.items()])
        finally:
            self._reporting = False

    def _on_set(self, params):
        from rcl_interfaces.msg import SetParametersResult
        changes = {}
        for p in params:
            f = self.fields.get(p.name)
            if f is None:
                continue  # e.g. use_sim_time: rclpy's own
            try:
                changes[p.name] = self._value(f, p.value)
            except ValueError as e:
                return SetParametersResult(successful=False, reason=f"{p.name}: {e}")
        if not changes:
            return SetParametersResult(successful=True)
        changed = [k for k, v in changes.items() if v != getattr(self.config, k)]
        if self._reporting:
            self._pending = (dataclasses.replace(self.config, **changes), [])
            return SetParametersResult(successful=True)
        try:
            new = dataclasses.replace(self.config, **changes)
            if self.check is not None:
                self.check(new)
            for validate in dict.fromkeys(self.validators[n] for n in changed
                                          if n in self.validators):
                validate(new)
        except (TypeError, ValueError, OSError) as e:
            return SetParametersResult(successful=False, reason=str(e).splitlines()[0]
                                       if str(e) else repr(e))
        self._pending = (new, changed)
        return SetParametersResult(successful=True)

    def _post_set(self, params) -> None:
        if self._pending is None:
            return
        new, changed = self._pending
        self._pending = None
        self.config = new
        for apply in dict.fromkeys(self.handlers[n] for n in changed if n in self.handlers):
            apply(new)


def range_text(rule: Rule) -> str:
    """What a range allows, in words: ">= 0", "in 1.0..60000.0"."""
    if rule.hi is None:
        return f">= {rule.lo}"
    if rule.lo is None:
        return f"<= {rule.hi}"
    return f"in {rule.lo}..{rule.hi}"


def _reason(e: Exception) -> str:
    text = str(e)
    return text.split("Reason: ", 1)[-1] if "Reason: " in text else text


# ---- the command line: flags as shorthands -------------------------------------------------------
def explicit_flags(parser: argparse.ArgumentParser, argv: list[str]) -> dict[str, Any]:
    """The flags given on the command line (and only those), by destination."""
    for action in parser._actions:  # noqa: SLF001 - argparse's documented-by-use action list
        if action.dest != "help":
            if action.help and "%(default)" in action.help:  # --help must still show it
                action.help = action.help.replace("%(default)s", str(action.default))
            action.default = argparse.SUPPRESS
    return vars(parser.parse_args(argv))


def params_file_paths(argv: list[str]) -> list[str]:
    """The `--params-file FILE` arguments of argv's --ros-args sections."""
    out, ros = [], False
    args = iter(argv)
    for a in args:
        if a == "--ros-args":
            ros = True
        elif a == "--":
            ros = False
        elif ros and a == "--params-file":
            out.append(next(args, ""))
    return out


def name_in_params_files(name_of: Callable[[Any], str], cls, rules: dict[str, Rule],
                         explicit: dict[str, Any], argv: list[str],
                         kinds: dict[str, str] | None = None) -> str | None:
    """The node name a parameter file gives a node named by its settings: its one section
    /NAME whose own values name the node NAME (`ros2 param dump /keeper_1` holds agent:
    keeper_1). None if no section, or several, do."""
    import yaml
    fields = {f.name: f for f in fields_of(cls, rules, kinds)}
    found = set()
    for path in params_file_paths(argv):
        try:
            with open(path) as f:
                doc = yaml.safe_load(f)
        except (OSError, yaml.YAMLError):
            continue  # rcl reports an unreadable file itself
        for key, section in (doc or {}).items() if isinstance(doc, dict) else ():
            name = str(key).removeprefix("/")
            values = section.get("ros__parameters") if isinstance(section, dict) else None
            if "*" in name or "/" in name or not isinstance(values, dict):
                continue  # wildcards and namespaces: not a name of ours
            try:
                own = {k: from_ros(v, fields[k].kind, fields[k].rule, fields[k].optional)
                       for k, v in values.items() if k in fields}
                if name_of(cls(**{**own, **explicit})) == name:
                    found.add(name)
            except (TypeError, ValueError, AttributeError):
                continue
    return found.pop() if len(found) == 1 else None


def declare_config(make_node: Callable[[str], Any], name_of: Callable[[Any], str], cls,
                   rules: dict[str, Rule], explicit: dict[str, Any], check=None,
                   kinds: dict[str, str] | None = None, defaults: dict[str, Any] | None = None,
                   argv: list[str] | None = None):
    """(node, NodeParams): make_node(name) -> Node, named name_of(config). `defaults` replace
    the dataclass's where its default stands for a value chosen at start (e.g. a file name), so
    the parameter says which.

    The first name comes from the flags and defaults, or from a --params-file in argv (the
    node's command line) whose one section names the node by its own values (a dump of
    /keeper_1 loads into a keeper started without --agent); when a parameter changes it (e.g.
    a keeper's agent set with -p), the node is made again under that name, so name and
    settings agree."""
    try:
        first = name_of(cls(**explicit))
        if argv:
            first = name_in_params_files(name_of, cls, rules, explicit, argv, kinds) or first
    except (TypeError, ValueError) as e:
        raise ConfigError(str(e)) from None
    node = make_node(first)
    try:
        params = NodeParams(node, cls, rules, explicit, check, kinds, defaults)
        wanted = name_of(params.config)
        if wanted != first:
            node.destroy_node()
            node = make_node(wanted)
            params = NodeParams(node, cls, rules, explicit, check, kinds, defaults)
    except ConfigError:
        node.destroy_node()
        raise
    return node, params


def fail(prog: str, error: Exception) -> None:
    """A bad setting: one line on stderr and exit status 2, as argparse does for a bad flag."""
    import sys
    print(f"{prog}: error: {error}", file=sys.stderr, flush=True)
    raise SystemExit(2)


# ---- parameter files ----------------------------------------------------------------------------
def params_yaml(node_key: str, cls, rules: dict[str, Rule], kinds: dict[str, str] | None = None,
                skip: tuple[str, ...] = (), header: str = "") -> str:
    """A --params-file with every default of `cls` under `node_key` (a node name or /**),
    each with its description as a comment; `skip`ped fields are listed in a comment only."""
    import yaml
    lines = [f"# {line}".rstrip() for par in header.splitlines()
             for line in textwrap.wrap(par, 96, break_on_hyphens=False, break_long_words=False)]
    lines += [f"{node_key}:", "  ros__parameters:"]
    base = dataclasses.asdict(cls())
    for f in fields_of(cls, rules, kinds):
        mode = "changeable at run time" if f.rule.changeable else "read-only"
        for line in textwrap.wrap(f"{f.description} [{mode}]", 92, break_on_hyphens=False):
            lines.append(f"    # {line}")
        value = yaml.safe_dump({f.name: to_ros(base[f.name], f.kind, f.rule)},
                               default_flow_style=True, width=1000).strip()[1:-1]
        lines.append(f"    {'# ' if f.name in skip else ''}{value}")
    return "\n".join(lines) + "\n"


def config_from_flags(prog: str, cls, rules: dict[str, Rule], flags: dict[str, Any],
                      check=None, kinds: dict[str, str] | None = None):
    """The config of the flags alone (no ROS parameters: e.g. bringup checking its children's
    command lines), checked as NodeParams checks; a bad value exits 2 with one line."""
    try:
        cfg = cls(**flags)
        for f in fields_of(cls, rules, kinds):
            value = to_ros(getattr(cfg, f.name), f.kind, f.rule)
            try:
                from_ros(value, f.kind, f.rule, f.optional)
            except ValueError as e:  # the error names the field, as the range errors do
                raise ValueError(f"{f.name} {e}") from None
            r = f.rule
            if f.kind in (INT, FLOAT) and ((r.lo is not None and value < r.lo)
                                           or (r.hi is not None and value > r.hi)):
                raise ValueError(f"{f.name} must be {range_text(r)}, got {value}")
            if r.choices and value not in r.choices:
                raise ValueError(f"{f.name} must be one of {', '.join(r.choices)}, got {value!r}")
        if check is not None:
            check(cfg)
    except (TypeError, ValueError, OSError) as e:
        fail(prog, str(e).splitlines()[0] if str(e) else repr(e))
    return cfg
