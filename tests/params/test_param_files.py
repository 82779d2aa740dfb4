"""The shipped parameter files (config/*.yaml): current with the code, and loadable by rcl."""
from __future__ import annotations

import dataclasses
import pathlib

import pytest
import yaml

from keepaway_sim.ros.param_files import PARAM_FILES, _specs, render

CONFIG = pathlib.Path(__file__).resolve().parents[2] / "config"


@pytest.mark.parametrize("name", PARAM_FILES)
def test_file_is_current(name):
    assert (CONFIG / name).read_text() == render(name), \
        f"config/{name} is stale: run scripts/write_param_files.py"


@pytest.mark.parametrize("name", PARAM_FILES)
def test_file_loads_into_a_node_as_the_defaults(name):
    import rclpy
    from rclpy.node import Node

    from keepaway_sim.ros.node_params import NodeParams
    _what, _exe, key, cls, rules, kinds, _skip = _specs()[name]
    values = yaml.safe_load((CONFIG / name).read_text())[key]["ros__parameters"]
    assert set(values) | set(_skip) == {f.name for f in dataclasses.fields(cls)}
    context = rclpy.Context()
    rclpy.init(context=context, args=["t", "--ros-args", "--params-file", str(CONFIG / name)])
    node = Node(key.strip("/*") or "keeper_0", context=context)
    try:
        cfg = NodeParams(node, cls, rules, {}, kinds=kinds).config
        assert cfg == cls()
        for k, v in values.items():
            assert node.get_parameter(k).value == v, k
    finally:
        node.destroy_node()
        context.try_shutdown()
