"""Fixtures of the parameter tests: node processes (tests/nodes' helpers), an in-test rclpy node."""
from __future__ import annotations

import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "nodes"))

from node_procs import Processes, spun_node  # noqa: E402


@pytest.fixture
def procs(tmp_path):
    p = Processes(tmp_path)
    yield p
    p.close()


@pytest.fixture
def ros_node():
    """An rclpy node in the test process, spun by a background executor thread."""
    with spun_node("keepaway_params_test") as node:
        yield node
