"""Checks for user-given values: numbers (type, finiteness, range), named in the error.

Ranges are written as intervals, "(0, inf)", "[0, 1]", "[1, 2**26]", so a message can quote
them. Used by the parameter dataclasses (representations, transfer methods), task names,
scenarios and every CLI option, so NaN, Infinity, negatives and strings fail the same way.
"""

from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass
from functools import lru_cache

_INTERVAL = re.compile(r"^\s*([\[(])\s*([^,]+?)\s*,\s*([^,]+?)\s*([\])])\s*$")


@dataclass(frozen=True)
class Interval:
    """A closed, open or half-open interval of numbers (bounds may be -inf / inf)."""

    low: float
    high: float
    low_closed: bool
    high_closed: bool
    text: str

    def contains(self, x: float) -> bool:
        above = x >= self.low if self.low_closed else x > self.low
        below = x <= self.high if self.high_closed else x < self.high
        return above and below


def _bound(text: str) -> float:
    text = text.strip()
    if text in ("inf", "+inf"):
        return math.inf
    if text == "-inf":
        return -math.inf
    if "**" in text:
        base, _, exp = text.partition("**")
        return float(int(base) ** int(exp))
    return float(text)


@lru_cache(maxsize=None)
def interval(text: str) -> Interval:
    """Parse "(0, inf)" / "[0, 1)" / "[1, 2**26]" (ValueError for a malformed one)."""
    m = _INTERVAL.match(text)
    if m is None:
        raise ValueError(f"malformed interval {text!r}")
    return Interval(_bound(m.group(2)), _bound(m.group(3)), m.group(1) == "[",
                    m.group(4) == "]", text.strip())


def check_number(value, where: str, within: str = "(-inf, inf)", integer: bool = False):
    """`value` as a finite float (or int if `integer`) inside `within`; else ValueError naming
    `where`, the value and what is valid. Booleans and strings are not numbers."""
    kind = "int" if integer else "a number"
    if isinstance(value, bool) or type(value).__name__ == "bool_" or not isinstance(
            value, numbers.Real):
        raise ValueError(f"{where}: expected {kind}, got {type(value).__name__} {value!r}")
    if integer and isinstance(value, numbers.Integral):
        value = int(value)
    elif integer:
        if not (math.isfinite(value) and float(value).is_integer()):
            raise ValueError(f"{where}: expected {kind}, got {type(value).__name__} {value!r}")
        value = int(value)
    if not integer:
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"{where}: must be a finite number, got {value!r}")
    rng = interval(within)
    if not rng.contains(value):
        raise ValueError(f"{where}: must be in {rng.text}, got {value!r}")
    return value


def parse_number(text: str, where: str, within: str = "(-inf, inf)", integer: bool = False):
    """A number typed on a command line (text), checked as `check_number` does."""
    s = str(text).strip()
    try:
        value = int(s) if integer else float(s)
    except ValueError:
        try:
            f = float(s)
        except ValueError:
            kind = "an integer" if integer else "a number"
            raise ValueError(f"{where}: expected {kind}, got {text!r}") from None
        value = f
    return check_number(value, where, within, integer)
