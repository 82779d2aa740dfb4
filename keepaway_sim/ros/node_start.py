"""The start every node's main() shares: end with a `ros2` launcher, parse the flags, then
rclpy and the node with its declared parameters, a bad setting one line and exit status 2.

No rclpy at import: a node's --help and its flag errors need no ROS.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

from keepaway_sim.ros.node_params import ConfigError, Rule, declare_config, fail
from keepaway_sim.ros.processes import end_with_ros2_parent


def parse_node_flags(argv: list[str] | None, parse: Callable[[list[str] | None], Any]):
    """parse(argv), once this process ends with a `ros2` launcher that started it."""
    # first of all: real `ros2 run`/`ros2 launch` forward no SIGTERM, and one that dies
    # while this node starts must end it too (its orphan would not know who started it)
    end_with_ros2_parent()
    return parse(argv)


def start_node(prog: str, argv: list[str] | None, flags: dict[str, Any], cls,
               rules: dict[str, Rule], name_of: Callable[[Any], str], check=None, *,
               kinds: dict[str, str] | None = None, defaults: dict[str, Any] | None = None,
               name_from_params_file: bool = False, then: Callable[[Any], Any] | None = None):
    """(node, params, then(config) or None): rclpy.init on [prog, *argv] (sys.argv if None), the
    node from declare_config; a bad setting, or a ValueError/OSError of then, exits 2 via fail."""
    import rclpy
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    from keepaway_sim.ros.topics import use_fast_dds_profile

    use_fast_dds_profile()
    ros_argv = sys.argv if argv is None else [prog, *argv]
    rclpy.init(args=ros_argv, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node, params = declare_config(Node, name_of, cls, rules, flags, check, kinds, defaults,
                                      argv=ros_argv if name_from_params_file else None)
        extra = None
        if then is not None:
            try:
                extra = then(params.config)
            except (ValueError, OSError) as e:
                node.destroy_node()
                raise ConfigError(str(e).splitlines()[0]) from None
    except ConfigError as e:
        rclpy.try_shutdown()
        fail(prog, e)
    return node, params, extra
