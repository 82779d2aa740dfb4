"""The one validator (keepaway_sim/typed.py): user dicts -> typed dataclasses, errors naming the
field, the same for representation/method Params (resolve_params) and scenario specs (build)."""
import math
from dataclasses import dataclass, field

import pytest

from keepaway_sim.typed import build, check_value, resolve_params


@dataclass(frozen=True)
class Inner:
    hours: float
    tag: str = "x"


@dataclass(frozen=True)
class Outer:
    LIMITS = {"count": "[1, 10]", "widths": "(0, inf)"}
    CHOICES = {"mode": ("fast", "slow")}
    count: int
    inner: Inner
    items: list[Inner] = field(default_factory=list)
    widths: tuple[float, ...] | None = None
    pairs: tuple[tuple[int, int], ...] = ()
    mode: str = "fast"
    flag: bool = False


def test_nested_mapping_becomes_typed_dataclasses():
    got = build(Outer, {"count": 3, "inner": {"hours": 1}, "items": [{"hours": 2.5}],
                        "widths": [0.5, 2], "pairs": [[0, 1], [2, 3]], "flag": True}, "sc")
    assert got == Outer(3, Inner(1.0), [Inner(2.5)], (0.5, 2.0), ((0, 1), (2, 3)), "fast", True)
    assert isinstance(got.inner.hours, float) and isinstance(got.widths, tuple)


@pytest.mark.parametrize("data, match", [
    ({"count": 3, "inner": {"hours": 1}, "cuont": 1}, r"^sc\.cuont: unknown field; valid: \["),
    ({"inner": {"hours": 1}}, r"^sc\.count: missing required field$"),
    ({"count": 3, "inner": {}}, r"^sc\.inner\.hours: missing required field$"),
    ({"count": 0, "inner": {"hours": 1}}, r"^sc\.count: must be in \[1, 10\], got 0$"),
    ({"count": True, "inner": {"hours": 1}}, r"^sc\.count: expected int, got bool True$"),
    ({"count": 3, "inner": {"hours": math.nan}}, r"^sc\.inner\.hours: must be a finite"),
    ({"count": 3, "inner": {"hours": 1}, "items": [{"hours": "2"}]},
     r"^sc\.items\[0\]\.hours: expected a number, got str '2'$"),
    ({"count": 3, "inner": {"hours": 1}, "widths": [1, -1]},
     r"^sc\.widths\[1\]: must be in \(0, inf\), got -1.0$"),
    ({"count": 3, "inner": {"hours": 1}, "pairs": [[0, 1, 2]]},
     r"^sc\.pairs\[0\]: expected 2 values, got 3$"),
    ({"count": 3, "inner": {"hours": 1}, "mode": "quick"},
     r"^sc\.mode: must be one of \['fast', 'slow'\], got 'quick'$"),
    ({"count": 3, "inner": {"hours": 1}, "flag": 1}, r"^sc\.flag: expected true or false, got "
                                                     r"int 1$"),
    ({"count": 3, "inner": {"hours": 1, "tag": 7}}, r"^sc\.inner\.tag: expected a string, got "
                                                    r"int 7$"),
    ({"count": 3, "inner": [1]}, r"^sc\.inner: expected a mapping, got list$"),
])
def test_bad_values_name_the_field(data, match):
    with pytest.raises(ValueError, match=match):
        build(Outer, data, "sc")


def test_resolve_params_defaults_and_names_unknown_keys():
    @dataclass(frozen=True)
    class Params:
        LIMITS = {"alpha": "(0, 1]"}
        alpha: float = 0.1
        hidden: tuple[int, ...] = (20,)

    assert resolve_params(Params, None) == Params()
    assert resolve_params(Params, {"hidden": [5, 6]}) == Params(hidden=(5, 6))
    with pytest.raises(ValueError, match=r"^unknown parameter\(s\) \['alpah'\] for "):
        resolve_params(Params, {"alpah": 0.2})
    with pytest.raises(ValueError, match=r"^--params\.alpha: must be in \(0, 1\], got 2.0$"):
        resolve_params(Params, {"alpha": 2}, "--params")
    with pytest.raises(TypeError, match="params must be a Params or a mapping"):
        resolve_params(Params, [1])


def test_optional_and_any():
    assert check_value(None, int | None, "x") is None
    assert check_value({"a": [1]}, dict, "x") == {"a": [1]}
    with pytest.raises(ValueError, match=r"^x: expected dict, got list \[1\]$"):
        check_value([1], dict, "x")
