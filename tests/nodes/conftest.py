"""Fixtures for the node tests: OS processes that every test ends, and an rclpy node in-process."""
from __future__ import annotations

import pytest

from node_procs import Processes, spun_node

@pytest.fixture
def procs(tmp_path):
    p = Processes(tmp_path)
    yield p
    p.close()


@pytest.fixture(scope="module")
def policy_keepers(tmp_path_factory):
    """Three hand_coded keeper processes shared by the tests of one module."""
    p = Processes(tmp_path_factory.mktemp("keepers"))
    p.keepers("--policy", "hand_coded")
    yield p
    p.close()


@pytest.fixture
def ros_node():
    """An rclpy node in the test process, spun by a background executor thread."""
    with spun_node("keepaway_test") as node:
        yield node


