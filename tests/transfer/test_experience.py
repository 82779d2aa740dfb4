"""Experience tables: MCAP round trip, filters, returns (2c) and error cases."""
from __future__ import annotations

import numpy as np
import pytest

from keepaway_sim import TaskConfig
from transfer_tools.bag import BagWriter
from transfer_tools.errors import NoExperienceError
from transfer_tools.experience.table import (
    ExperienceTable, episode_returns, from_messages, read_experience, to_messages,
    write_experience,
)
from transfer_tools.experience.collect import FixedPolicy, play


TUPLES = 600  # enough for a dozen whole episodes of hand-coded keepers (UT skills hold longer)


@pytest.fixture(scope="module")
def played() -> ExperienceTable:
    task = TaskConfig()
    result = play(task, [FixedPolicy(task, "hand_coded")], seed=3, rows=TUPLES, record=True)
    return result.experience


def test_round_trip_through_mcap_is_identical(tmp_path, played):
    path = tmp_path / "exp.mcap"
    write_experience(path, played)
    again = read_experience(path)
    assert len(again) == TUPLES and again.equals(played)
    assert again.agents == ["keeper_0", "keeper_1", "keeper_2"]
    assert np.isnan(again.state[again.terminal]).all()
    assert (again.action[again.terminal] == -1).all()


def test_round_trip_keeps_q_values(tmp_path):
    from keeper_agents.representations import make_representation
    task = TaskConfig()
    rep = make_representation("cmac", task, {"n_tilings": 4, "table_size": 4096}, seed=1)
    table = play(task, [rep], seed=2, rows=120, record=True, learning=True).experience
    assert np.isfinite(table.q_values[table.decisions]).all()
    path = tmp_path / "q.mcap"
    write_experience(path, table)
    assert read_experience(path).equals(table)
    assert from_messages(to_messages(table)).equals(table)


def test_filters(tmp_path, played):
    path = tmp_path / "exp.mcap"
    write_experience(path, played)
    only = read_experience(path, agents="keeper_1")
    assert only.agents == ["keeper_1"] and len(only) == int((played.agent == "keeper_1").sum())
    lo, hi = int(played.episode[50]), int(played.episode[150])
    window = read_experience(path, episodes=(lo, hi))
    assert window.equals(played.select((played.episode >= lo) & (played.episode <= hi)))
    tail = read_experience(path, agents=["keeper_0", "keeper_2"], last=40)
    keep = np.flatnonzero(played.agent != "keeper_1")[-40:]
    assert tail.equals(played.select(keep))


def test_unknown_agent_and_bag_without_experience(tmp_path, played):
    path = tmp_path / "exp.mcap"
    write_experience(path, played)
    with pytest.raises(NoExperienceError, match=r"exp.mcap: no experience of agent\(s\) "
                                                r"\['keeper_9'\]; agents: \['keeper_0'"):
        read_experience(path, agents="keeper_9")
    other = tmp_path / "episodes.mcap"
    with BagWriter(other) as writer:
        writer.write("/keepaway/episodes", {"episode": 1}, 0,
                     type_name="keepaway_msgs/msg/EpisodeSummary")
    with pytest.raises(NoExperienceError, match=r"episodes.mcap: no experience topics.*"
                                                r"topics: \['/keepaway/episodes'\]"):
        read_experience(other)


def _hand_made() -> ExperienceTable:
    """keeper_0: decisions at cycles 0, 3, 10, episode ends at 14; keeper_1 decides once."""
    rows = [  # agent, episode, cycle, action, reward, terminal
        ("keeper_0", 0, 0, 0, 0, False), ("keeper_1", 0, 2, 2, 0, False),
        ("keeper_0", 0, 3, 1, 3, False), ("keeper_0", 0, 10, 2, 7, False),
        ("keeper_0", 0, 14, -1, 4, True), ("keeper_1", 0, 14, -1, 12, True),
        ("keeper_0", 1, 0, 0, 0, False),  # episode 1 has no end in the table
    ]
    msgs = []
    for agent, ep, cyc, act, rew, term in rows:
        msgs.append(dict(stamp=dict(sec=0, nanosec=cyc), agent=agent, episode=ep, cycle=cyc,
                         task="3v2", num_keepers=3, num_takers=2, region_size_m=20.0,
                         representation="neat", state=[] if term else [float(cyc)] * 13,
                         action=act, reward=rew, terminal=term, q_values=[],
                         q_chosen=float("nan")))
    return from_messages(msgs)


def test_returns_of_a_hand_made_episode():
    returns = episode_returns(_hand_made())
    expected = [3 + 7 + 4, 12, 7 + 4, 4, np.nan, np.nan, np.nan]
    np.testing.assert_array_equal(returns, expected)


def test_returns_on_a_played_stream_sum_to_episode_lengths(played):
    returns = episode_returns(played)
    first = (played.reward == 0) & played.decisions  # first decision of an agent's episode
    complete = first & np.isfinite(returns)
    assert complete.sum() > 10
    ends = {(a, e): c for a, e, c, t in zip(played.agent, played.episode, played.cycle,
                                             played.terminal) if t}
    for i in np.flatnonzero(complete):
        assert returns[i] == ends[(played.agent[i], played.episode[i])] - played.cycle[i]
