"""Fixtures of the multi-host tests: a bridged test network of namespaces, processes on it."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

import netns

sys.path.insert(0, str(Path(__file__).parents[1] / "nodes"))  # node_procs: reference episodes

_why_not = netns.available()
pytestmark = pytest.mark.skipif(_why_not is not None, reason=_why_not or "")


def pytest_collection_modifyitems(items):
    for item in items:
        if "multihost" in str(item.fspath) and _why_not is not None:
            item.add_marker(pytest.mark.skip(reason=f"multi-host tests: {_why_not}"))


@pytest.fixture(scope="module")
def net():
    """Five hosts: h0 simulator, h1-h3 keepers, h4 recorder (removed after the module)."""
    with netns.TestNetwork(5) as network:
        yield network
