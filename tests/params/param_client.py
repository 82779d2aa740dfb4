"""A remote node's parameters through rclpy's parameter services (what `ros2 param` calls)."""
from __future__ import annotations

import time

import yaml

from node_procs import call


class RemoteParams:
    """list/describe/get/set/dump of the node `name`, from the test's node."""

    def __init__(self, node, name: str):
        from rcl_interfaces.srv import (DescribeParameters, GetParameters, ListParameters,
                                        SetParameters)
        self.name = name
        base = name if name.startswith("/") else f"/{name}"
        self._list = node.create_client(ListParameters, f"{base}/list_parameters")
        self._describe = node.create_client(DescribeParameters, f"{base}/describe_parameters")
        self._get = node.create_client(GetParameters, f"{base}/get_parameters")
        self._set = node.create_client(SetParameters, f"{base}/set_parameters")

    def names(self) -> list[str]:
        from rcl_interfaces.srv import ListParameters
        return sorted(call(self._list, ListParameters.Request()).result.names)

    def describe(self, names: list[str]) -> dict:
        from rcl_interfaces.srv import DescribeParameters
        out = call(self._describe, DescribeParameters.Request(names=names)).descriptors
        return {d.name: d for d in out}

    def get(self, names: list[str]) -> dict:
        from rcl_interfaces.srv import GetParameters
        from rclpy.parameter import parameter_value_to_python
        values = call(self._get, GetParameters.Request(names=names)).values
        return {n: parameter_value_to_python(v) for n, v in zip(names, values)}

    def set(self, name: str, value):
        """(successful, reason) of setting one parameter."""
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter
        req = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
        result = call(self._set, req).results[0]
        return result.successful, result.reason

    def dump(self) -> str:
        """The YAML `ros2 param dump` prints: every parameter under the node's name."""
        names = self.names()
        base = self.name if self.name.startswith("/") else f"/{self.name}"
        return yaml.safe_dump({base: {"ros__parameters": self.get(names)}})


def wait_for(condition, timeout_s: float, what: str, poll_s: float = 0.05) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(poll_s)
