"""Shared argparse helpers of the transfer CLIs: JSON parameters, episode ranges, errors."""
from __future__ import annotations

import json
import sys
from typing import Any, Callable


def json_dict(text: str) -> dict[str, Any]:
    """A JSON object from the command line (argparse type)."""
    try:
        value = json.loads(text)
    except ValueError as exc:
        raise ValueError(f"not valid JSON: {text!r} ({exc})") from None
    if not isinstance(value, dict):
        raise ValueError(f"expected a JSON object like '{{\"passes\": 5}}', got {text!r}")
    return value


def episode_range(text: str) -> tuple[int, int]:
    """`A:B` (inclusive), `A:` or `:B` -> (first, last)."""
    first, sep, last = text.partition(":")
    if not sep:
        raise ValueError(f"episodes must look like FIRST:LAST, got {text!r}")
    return int(first or 0), int(last) if last else 2 ** 62


def run_cli(prog: str, body: Callable[[], int]) -> int:
    """Run a CLI body; user errors become one line on stderr and exit status 1."""
    try:
        return body()
    except (ValueError, OSError, KeyError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"{prog}: error: {message}", file=sys.stderr)
        return 1
