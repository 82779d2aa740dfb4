"""Fixtures of the reliability sweeps: the inputs every CLI table needs, built once."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

import cli_tables  # noqa: E402


@pytest.fixture(scope="session")
def fx(tmp_path_factory):
    """Placeholder -> path of the tables' inputs (checkpoint, bag, trained run, scenarios)."""
    return cli_tables.fixtures(tmp_path_factory.mktemp("reliability"))


@pytest.fixture
def task():
    """3v2 on the 20 m region."""
    from keepaway_sim import TaskConfig
    return TaskConfig()
