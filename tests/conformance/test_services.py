"""`ros2 service call` on a running keeper: the swap and checkpoint services, valid and invalid.

A rejected request gets success: False with the reason, and the keeper keeps running."""
from __future__ import annotations

import re

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SWAP = ("/keepaway/keeper_0/swap_representation", "keepaway_msgs/srv/SwapRepresentation")
SAVE = ("/keepaway/keeper_0/save_checkpoint", "keepaway_msgs/srv/SaveCheckpoint")


def call(ros2, service, request: str):
    """`ros2 service call` (waits for the service); (success, message) of the response."""
    result = ros2.until(["service", "call", *service, request],
                        lambda r: r.returncode == 0 and "response:" in r.stdout,
                        timeout_s=240, per_call_s=180)
    m = re.search(r"success=(True|False), message=(['\"])(.*)\2\)", result.stdout, re.DOTALL)
    assert m, result.stdout
    return m.group(1) == "True", m.group(3)


def still_running(graph, ros2):
    assert graph.procs.procs["keeper_0"].poll() is None, graph.procs.log("keeper_0")
    graph.wait_nodes()


def test_service_list_has_both_services(lockstep_graph, ros2):
    def listed(r):
        return all(f"{name} [{ty}]" in r.stdout for name, ty in (SWAP, SAVE))
    ros2.until(["service", "list", "-t"], listed)


def test_save_checkpoint(lockstep_graph, ros2, tmp_path):
    path = tmp_path / "saved.npz"
    ok, message = call(ros2, SAVE, f"{{path: '{path}'}}")
    assert ok, message
    assert path.is_file() and path.stat().st_size > 0


def test_save_checkpoint_to_an_impossible_path_is_rejected(lockstep_graph, ros2, tmp_path):
    path = tmp_path / "no_such_dir" / "deeper" / "x.npz"
    (tmp_path / "no_such_dir").write_text("a file, not a folder")
    ok, message = call(ros2, SAVE, f"{{path: '{path}'}}")
    assert not ok and message
    assert not path.exists()
    still_running(lockstep_graph, ros2)


@pytest.mark.parametrize("request_text, reason", [
    ("{representation: no_such_rep, method: fresh}", "no_such_rep"),
    ("{representation: rbf, method: no_such_method}", "no_such_method"),
    ("{representation: rbf, parameters: 'not json', method: fresh}", "json"),
])
def test_invalid_swap_is_rejected(lockstep_graph, ros2, request_text, reason):
    ok, message = call(ros2, SWAP, request_text)
    assert not ok
    assert reason.lower() in message.lower(), message
    still_running(lockstep_graph, ros2)


def test_valid_swap_succeeds_and_the_parameter_follows(lockstep_graph, ros2):
    ok, message = call(ros2, SWAP, "{representation: rbf, method: fresh}")
    assert ok, message
    got = ros2.until(["param", "get", "/keeper_0", "representation"],
                     lambda r: r.returncode == 0 and "rbf" in r.stdout)
    assert "rbf" in got.stdout
    still_running(lockstep_graph, ros2)
