"""Shared command-line pieces: a parser whose errors are one line, checked number types, the
existing-file/folder types and `--force`. Every CLI of the package builds on these."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from keepaway_sim.validation import parse_number


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (`prog: error: ...`) and exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message.splitlines()[0] if message else ''}\n")


def number(within: str = "(-inf, inf)", integer: bool = False):
    """argparse type: a finite number (int if `integer`) inside the interval `within`."""
    def parse(text: str):
        try:
            return parse_number(text, "", within, integer)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e).removeprefix(": ")) from None
    parse.__name__ = "integer" if integer else "number"
    return parse


SEED = number("[0, 2**32)", integer=True)
"""a seed: numpy and torch take non-negative integers below 2**32 (and the simulator does)"""


def task_name(text: str) -> str:
    """argparse type: an NvM task name the simulator can play (checked by TaskConfig)."""
    from keepaway_sim.task import TaskConfig
    try:
        return TaskConfig.from_name(text).name
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def existing_file(text: str) -> str:
    """argparse type: a path that is an existing file (not a folder)."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a directory, expected a file")
    if not path.is_file():
        raise argparse.ArgumentTypeError(f"{text}: no such file")
    return text


def existing_path(text: str) -> str:
    """argparse type: an existing file or folder (a bag may be either)."""
    if not Path(text).exists():
        raise argparse.ArgumentTypeError(f"{text}: no such file or directory")
    return text


def existing_dir(text: str) -> str:
    """argparse type: an existing folder."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a file, expected a directory")
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: no such directory")
    return text


def add_force(p: argparse.ArgumentParser) -> None:
    """--force: allow replacing existing outputs (never inputs)."""
    p.add_argument("--force", action="store_true",
                   help="replace existing output files (inputs are never overwritten)")


def fail(prog: str, message) -> int:
    """Print one error line for `prog` and return exit status 2."""
    text = str(message).splitlines()[0] if str(message) else type(message).__name__
    print(f"{prog}: error: {text}", file=sys.stderr)
    return 2
