"""Runtime swap: cmac -> rbf by service and by parameter, cmac -> cmac2d by Complexification,
with no missed lockstep cycle; bad requests are rejected with a reason and change nothing."""
import time

import pytest
from keepaway_msgs.msg import Experience
from keepaway_msgs.srv import SwapRepresentation
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters

from keepaway_sim.ros.topics import READER_QOS

from node_procs import call

pytestmark = pytest.mark.ros


def wait_for(condition, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


BAD_REQUESTS = [
    (dict(representation="nope"), "unknown representation 'nope'; valid:"),
    (dict(representation="rbf", parameters='{"bogus": 1}'), "unknown parameter(s) ['bogus']"),
    (dict(representation="rbf", parameters="[1, 2]"), "parameters must be a JSON object"),
    (dict(representation="rbf", method="telepathy"), "unknown method 'telepathy'"),
    (dict(representation="rbf", method="checkpoint", source_path="/no/such.npz"),
     "does not exist"),
]


def test_swap_while_running(procs, ros_node):
    seen = {0: [], 1: [], 2: []}
    for k in seen:
        ros_node.create_subscription(Experience, f"/keepaway/keeper_{k}/experience",
                                     lambda m, k=k: seen[k].append(m.representation), READER_QOS)
    procs.keepers("--representation", "cmac", "--seed", "3")
    swap = ros_node.create_client(SwapRepresentation, "/keepaway/keeper_0/swap_representation")
    swap2 = ros_node.create_client(SwapRepresentation, "/keepaway/keeper_2/swap_representation")
    setp = ros_node.create_client(SetParameters, "/keeper_1/set_parameters")
    for client in (swap, swap2, setp):
        assert client.wait_for_service(timeout_sec=60)
    sim = procs.sim("--seed", "3", "--hours", "3", "--decision-timeout", "2")
    sim.wait_until(lambda: len(sim.episodes) >= 10, 300, "10 episodes")

    for fields, reason in BAD_REQUESTS:
        response = call(swap, SwapRepresentation.Request(**fields))
        assert not response.success and reason in response.message, response.message
    mark = len(seen[0])
    wait_for(lambda: len(seen[0]) > mark + 20, 60, "keeper_0 to keep deciding")
    assert set(seen[0]) == {"cmac"}  # the rejected requests changed nothing

    response = call(swap, SwapRepresentation.Request(representation="rbf", method="fresh"))
    assert response.success, response.message
    assert "cmac -> rbf" in response.message
    bad = call(setp, SetParameters.Request(parameters=[Parameter(
        name="representation",
        value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="nope"))]))
    assert not bad.results[0].successful and "valid" in bad.results[0].reason
    good = call(setp, SetParameters.Request(parameters=[Parameter(
        name="representation",
        value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="rbf"))]))
    assert good.results[0].successful, good.results[0].reason
    complexified = call(swap2, SwapRepresentation.Request(representation="cmac2d",
                                                          method="complexification"))
    assert complexified.success and "cmac -> cmac2d (complexify)" in complexified.message
    wait_for(lambda: seen[0][-1:] == seen[1][-1:] == ["rbf"] and seen[2][-1:] == ["cmac2d"],
             300, "the keepers to act with their new representations")
    episodes = len(sim.episodes)
    sim.wait_until(lambda: len(sim.episodes) >= episodes + 5, 300, "5 more episodes")
    end = sim.interrupt()

    assert set(end["defaulted"].values()) == {0}  # no due decision was missed, swap included
    assert end["stale"] == 0
    for k, new in ((0, "rbf"), (1, "rbf"), (2, "cmac2d")):  # one switch, never back
        names = seen[k]
        switch = names.index(new)
        assert set(names[:switch]) == {"cmac"} and set(names[switch:]) == {new}
