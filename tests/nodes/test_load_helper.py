"""The load helper really runs its busy processes, and ends every one of them."""
import os
import sys
import time

import pytest

sys.path.insert(0, os.path.dirname(os.path.dirname(__file__)))
import load  # noqa: E402  (tests/load.py)


def cpu_seconds(pid: int) -> float:
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_load_spins_and_stops():
    with load.Load(2) as busy:
        pids = [p.pid for p in busy.procs]
        deadline = time.monotonic() + 120
        while min(cpu_seconds(p) for p in pids) < 0.2:  # each one is burning CPU
            assert time.monotonic() < deadline, "load processes use no CPU"
            time.sleep(0.1)
    assert all(p.returncode is not None for p in busy.procs) or busy.procs == []
    for pid in pids:
        assert not os.path.exists(f"/proc/{pid}") or "Z" in open(f"/proc/{pid}/stat").read()


def test_load_from_env(monkeypatch):
    monkeypatch.setenv(load.ENV, "0")
    assert load.from_env() is None
    monkeypatch.setenv(load.ENV, "two")
    with pytest.raises(ValueError, match="whole number"):
        load.from_env()
