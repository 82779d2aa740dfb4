"""Fixtures for the node tests: OS processes that every test ends, and an rclpy node in-process."""
from __future__ import annotations

import os
import threading

import pytest

from node_procs import Processes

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
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"keepaway_test_{os.getpid()}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    yield node
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=context)
    thread.join(5)


