"""The offline keeper's core without ROS: the transfer CLI's filters and training, same result."""
from __future__ import annotations

import numpy as np
import pytest

from keeper_agents.ros.offline_keeper import (
    OfflineConfig, missing_tuples, train_offline,
)
from transfer_tools.bag import BagReader
from transfer_tools.cli.collect import main as collect_main
from transfer_tools.cli.transfer import main as transfer_main
from transfer_tools.errors import NoExperienceError


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp("offline") / "hand_coded.mcap"
    assert collect_main(["--policy", "hand_coded", "--tuples", "400", "--seed", "1",
                         "--out", str(path)]) == 0
    return path


def tuples(bag, agent="keeper_2"):
    return [m.message for m in BagReader(bag).messages(f"/keepaway/{agent}/experience")]


def test_training_equals_the_transfer_cli(bag, tmp_path):
    cfg = OfflineConfig(agents=("keeper_2",), method="policy_to_value", target="rbf",
                        target_params={"n_tilings": 4}, params={"passes": 2}, episodes=(0, 12),
                        seed=5, out=str(tmp_path / "offline.npz"))
    lines = []
    result, path = train_offline(tuples(bag), cfg, lines.append)
    assert lines[0].startswith("received /keepaway/keeper_2/experience: ") and \
        "acted: hand_coded" in lines[0]
    assert transfer_main(["--method", "policy_to_value", "--bag", str(bag), "--agent",
                          "keeper_2", "--target", "rbf", "--target-params", '{"n_tilings": 4}',
                          "--params", '{"passes": 2}', "--episodes", "0:12", "--seed", "5",
                          "--quiet", "--out", str(tmp_path / "cli.npz")]) == 0
    a, b = np.load(path), np.load(tmp_path / "cli.npz")
    assert sorted(a.files) == sorted(b.files)
    for key in a.files:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


def test_nothing_received_and_wrong_source_are_errors(bag):
    with pytest.raises(NoExperienceError, match="no experience tuples received"):
        train_offline([], OfflineConfig(), print)
    with pytest.raises(ValueError, match=r"recorded by \['hand_coded'\], not 'cmac'"):
        train_offline(tuples(bag), OfflineConfig(agents=("keeper_2",), method="policy_to_value",
                                                 source="cmac"), lambda _: None)


def test_missing_tuples_of_the_end_marker():
    assert missing_tuples({"/a": 3, "/b": 2}, {"/a": 3, "/b": 1}) == {"/b": 1}
    assert missing_tuples({"/a": 3}, {"/a": 4}) == {}
