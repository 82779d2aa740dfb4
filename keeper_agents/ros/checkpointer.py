"""Periodic checkpoints off the decision path: a snapshot is handed to a writer thread.

The snapshot (a copy of the representation, taken between two decisions) is written with the
representation's own atomic `save` (temporary name + rename), so a keeper killed at any moment
leaves its previous checkpoint intact and a restart resumes from the last one written.
"""

from __future__ import annotations

import copy
import threading
from collections.abc import Callable


class Checkpointer:
    """Writes the latest submitted snapshot to `path` on its own thread (older ones dropped)."""

    def __init__(self, path: str, say: Callable[[str], None], warn: Callable[[str], None]):
        self.path, self.say, self.warn = path, say, warn
        self.written = 0
        self.failed = 0
        self._next = None
        self._cond = threading.Condition()
        self._closed = False
        self._busy = False
        self._thread = threading.Thread(target=self._run, name="checkpoint-writer", daemon=True)
        self._thread.start()

    def submit(self, representation) -> None:
        """Snapshot `representation` now (a deep copy) and write it soon."""
        snapshot = copy.deepcopy(representation)
        with self._cond:
            self._next = snapshot
            self._cond.notify()

    def _run(self) -> None:
        while True:
            with self._cond:
                while self._next is None and not self._closed:
                    self._cond.wait()
                if self._next is None:
                    return
                rep, self._next, self._busy = self._next, None, True
            try:
                rep.save(self.path)
                self.written += 1
            except Exception as e:  # noqa: BLE001 - a failed write must not stop the keeper
                self.failed += 1
                self.warn(f"periodic checkpoint not written to {self.path}: {e}")
            with self._cond:
                self._busy = False
                self._cond.notify_all()

    def close(self, timeout_s: float) -> bool:
        """Finish the pending write (bounded); True if nothing is left unwritten."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        self._thread.join(timeout_s)
        return not self._thread.is_alive()
