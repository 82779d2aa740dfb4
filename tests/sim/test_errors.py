"""Bad configuration fails with a clear one-line ValueError."""

import pytest

from keepaway_sim import KeepawayGame, KeepawayParams, ServerParams, TaskConfig, make_policy


@pytest.mark.parametrize("kwargs, match", [
    ({"region_size_m": -20.0}, r"region_size_m: must be in \[8, 68\]"),
    ({"region_size_m": 0.0}, r"region_size_m: must be in \[8, 68\]"),
    ({"region_size_m": 5.0}, r"region_size_m: must be in \[8, 68\]"),
    ({"region_size_m": float("nan")}, "region_size_m: must be a finite number"),
    ({"n_keepers": 0}, r"n_keepers: must be in \[2, 11\]"),
    ({"n_keepers": 1}, r"n_keepers: must be in \[2, 11\]"),
    ({"n_takers": 0}, r"n_takers: must be in \[1, 11\]"),
    ({"n_keepers": 2.5}, "n_keepers: expected int"),
])
def test_bad_task(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TaskConfig(**kwargs)


def test_bad_task_name():
    with pytest.raises(ValueError, match="task name must look like '3v2'"):
        TaskConfig.from_name("3x2")
    assert TaskConfig.from_name("4v3").name == "4v3"


def test_unknown_policy_lists_valid_names():
    with pytest.raises(ValueError, match="unknown policy 'greedy'; valid: always_hold, "
                                         "hand_coded, random"):
        make_policy("greedy", TaskConfig(), 0)


def test_bad_server_and_keepaway_params():
    with pytest.raises(ValueError, match="ServerParams.ball_decay must be a finite number"):
        ServerParams(ball_decay=-0.1)
    with pytest.raises(ValueError, match="ServerParams.player_decay must be in"):
        ServerParams(player_decay=1.5)
    with pytest.raises(ValueError, match="KeepawayParams.take_cycles"):
        KeepawayParams(take_cycles=0)


def test_bad_action_and_keeper_ids():
    game = KeepawayGame(TaskConfig(), seed=0)
    while not game.deciding_keepers():
        game.step({})
    k = game.deciding_keepers()[0]
    with pytest.raises(ValueError, match=r"must be an int in 0\.\.2"):
        game.step({k: 3})
    with pytest.raises(ValueError, match=r"keeper id must be in 0\.\.2"):
        game.state(5)


def test_bad_seed():
    with pytest.raises(ValueError, match="seed must be a non-negative int"):
        KeepawayGame(TaskConfig(), seed=-1)
    with pytest.raises(ValueError, match="seed must be"):
        KeepawayGame(TaskConfig(), seed="abc")
