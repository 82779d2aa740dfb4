"""Patience: how a node waits for something it cannot work without (the simulator's states).

It says so once the wait is noticeable, then every `every_s`, and gives up after `timeout_s`
without a sign (0 = wait forever), so a node whose peer died neither hangs silently nor forever.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable


class Patience:
    """Tracks the time since the last sign of `what`; `check` logs and says when to give up."""

    def __init__(self, what: str, timeout_s: float, say: Callable[[str], None],
                 quiet_s: float = 2.0, every_s: float = 10.0,
                 clock: Callable[[], float] = time.monotonic):
        if not math.isfinite(timeout_s) or timeout_s < 0:
            raise ValueError(f"timeout must be a finite number >= 0, got {timeout_s}")
        self.what, self.timeout_s, self.say = what, timeout_s, say
        self.quiet_s, self.every_s, self.clock = quiet_s, every_s, clock
        self.since = clock()
        self._next_say = self.since + quiet_s

    def heard(self) -> None:
        """A sign of life: the wait starts over."""
        self.since = self.clock()
        self._next_say = self.since + self.quiet_s

    def waited(self) -> float:
        return self.clock() - self.since

    def check(self) -> bool:
        """Log while waiting (once, then every every_s); True once the timeout has passed."""
        now = self.clock()
        waited = now - self.since
        if self.timeout_s and waited >= self.timeout_s:
            return True
        if now >= self._next_say:
            limit = (f"giving up after {self.timeout_s:g} s" if self.timeout_s
                     else "waiting forever (timeout 0)")
            self.say(f"waiting for {self.what}: nothing for {waited:.0f} s; {limit}")
            self._next_say = now + self.every_s
        return False

    def give_up_message(self) -> str:
        return f"no sign of {self.what} for {self.waited():.0f} s (timeout {self.timeout_s:g} s)"
