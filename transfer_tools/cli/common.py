"""Shared argparse helpers of the transfer CLIs: JSON parameters, episode ranges, errors."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any, Callable

from keepaway_sim.validation import check_number


def json_dict(text: str) -> dict[str, Any]:
    """A JSON object from the command line (argparse type; numbers are checked by the
    parameters' dataclasses, NaN and Infinity included)."""
    try:
        value = json.loads(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"not valid JSON: {text!r} ({exc})") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError(f"expected a JSON object like '{{\"passes\": 5}}', "
                                         f"got {text!r}")
    return value


def episode_range(text: str) -> tuple[int, int]:
    """`A:B` (inclusive), `A:` or `:B` -> (first, last)."""
    first, sep, last = text.partition(":")
    try:
        if not sep:
            raise ValueError
        lo = check_number(int(first or 0), "FIRST", "[0, 2**62]", integer=True)
        hi = check_number(int(last), "LAST", "[0, 2**62]", integer=True) if last else 2 ** 62
    except ValueError:
        raise argparse.ArgumentTypeError(f"episodes must look like FIRST:LAST (integers >= 0), "
                                         f"got {text!r}") from None
    if hi < lo:
        raise argparse.ArgumentTypeError(f"episodes {text!r}: LAST is before FIRST")
    return lo, hi


def run_cli(prog: str, body: Callable[[], int]) -> int:
    """Run a CLI body; user errors become one line on stderr and exit status 1 (a
    KeyError's message is its key: say which)."""
    try:
        return body()
    except (ValueError, OSError, KeyError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"{prog}: error: {message}", file=sys.stderr)
        return 1
