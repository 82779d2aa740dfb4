"""SaveCheckpoint on request and on shutdown; a keeper starts from a checkpoint; failures are
answered with a reason while the keeper goes on."""
import signal

import pytest
from keepaway_msgs.srv import SaveCheckpoint, SwapRepresentation

from keepaway_sim import TaskConfig
from keeper_agents.representations import load_representation

from node_procs import call

pytestmark = pytest.mark.ros


def test_save_on_request_and_shutdown_then_start_from_it(procs, ros_node, tmp_path):
    keeper = procs.keeper(0, "--representation", "rbf", "--seed", "9")
    save = ros_node.create_client(SaveCheckpoint, "/keepaway/keeper_0/save_checkpoint")
    asked = tmp_path / "asked.npz"
    response = call(save, SaveCheckpoint.Request(path=str(asked)))
    assert response.success and response.message == str(asked)
    assert load_representation(asked, TaskConfig()).name == "rbf"
    refused = call(save, SaveCheckpoint.Request(path="/proc/no/such/dir/x.npz"))
    assert not refused.success and refused.message.startswith("not saved:")
    again = call(save, SaveCheckpoint.Request(path=""))  # the default path still works
    assert again.success and again.message == str(tmp_path / "keeper_0.npz")

    keeper.send_signal(signal.SIGINT)
    assert keeper.wait(60) == 0
    default = tmp_path / "keeper_0.npz"
    assert "saved " + str(default) in procs.log(keeper)
    restarted = procs.keeper(0, "--checkpoint", str(default))
    swap = ros_node.create_client(SwapRepresentation, "/keepaway/keeper_0/swap_representation")
    wrong = call(swap, SwapRepresentation.Request(representation="cmac", method="checkpoint",
                                                  source_path=str(asked)))
    assert not wrong.success and "holds 'rbf', not 'cmac'" in wrong.message
    right = call(swap, SwapRepresentation.Request(representation="rbf", method="checkpoint",
                                                  source_path=str(asked)))
    assert right.success and "rbf -> rbf (checkpoint)" in right.message
    assert restarted.poll() is None
    assert "keeper_0 acting with rbf" in procs.log(restarted)


def test_policy_keeper_refuses_swap_and_save(procs, ros_node):
    procs.keeper(1, "--policy", "random")
    swap = ros_node.create_client(SwapRepresentation, "/keepaway/keeper_1/swap_representation")
    response = call(swap, SwapRepresentation.Request(representation="rbf"))
    assert not response.success and "acts with the policy 'random'" in response.message
    save = ros_node.create_client(SaveCheckpoint, "/keepaway/keeper_1/save_checkpoint")
    refused = call(save, SaveCheckpoint.Request(path=""))
    assert not refused.success and "nothing to save" in refused.message
