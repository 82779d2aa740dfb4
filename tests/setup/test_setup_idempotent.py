"""A second set-up run changes nothing (every step up to date, no file in the venv touched)."""
import os
import pathlib
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PREFIX = pathlib.Path(sys.prefix)


def snapshot(folder: pathlib.Path) -> dict[str, tuple[int, int]]:
    """Every file under folder: (size, mtime in ns), skipping bytecode caches."""
    found = {}
    for path in folder.rglob("*"):
        if path.is_file() and "__pycache__" not in path.parts:
            stat = path.stat()
            found[str(path.relative_to(folder))] = (stat.st_size, stat.st_mtime_ns)
    return found


@pytest.mark.slow
def test_second_setup_changes_nothing():
    if not (PREFIX / ".keepaway-stamps").is_dir():
        pytest.fail(f"{PREFIX} was not made by scripts/setup.sh; run the tests with scripts/test.sh")
    env = dict(os.environ, KEEPAWAY_VENV=str(PREFIX))
    before = snapshot(PREFIX)
    start = time.monotonic()
    result = subprocess.run(["bash", str(ROOT / "scripts/setup.sh")], capture_output=True,
                            text=True, env=env, timeout=1800)
    elapsed = time.monotonic() - start
    assert result.returncode == 0, result.stderr
    steps = [line for line in result.stdout.splitlines() if line.startswith("setup: ")][:-1]
    assert steps and all(line.endswith("up to date") for line in steps), result.stdout
    assert snapshot(PREFIX) == before
    print(f"second set-up run: {elapsed:.2f} s")
