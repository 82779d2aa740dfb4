"""The one experience filter (transfer_tools.experience.filter), used by `read_experience` (the
transfer CLI) and the offline keeper node: episode range (inclusive), then the last N."""
from types import SimpleNamespace

import pytest

from transfer_tools.errors import TransferError
from transfer_tools.experience.filter import select_tuples

# episodes 0..4, three tuples each, in arrival order
MESSAGES = [SimpleNamespace(episode=e, cycle=c) for e in range(5) for c in range(3)]


def key(chosen):
    return [(m.episode, m.cycle) for m in chosen]


def test_no_filter_keeps_every_tuple_in_order():
    assert select_tuples(MESSAGES) == MESSAGES


def test_episode_range_is_inclusive():
    assert key(select_tuples(MESSAGES, episodes=(1, 2))) == [(1, 0), (1, 1), (1, 2),
                                                             (2, 0), (2, 1), (2, 2)]


def test_last_applies_after_the_episode_range():
    assert key(select_tuples(MESSAGES, episodes=(0, 1), last=2)) == [(1, 1), (1, 2)]
    assert key(select_tuples(MESSAGES, last=4)) == [(3, 2), (4, 0), (4, 1), (4, 2)]
    assert select_tuples(MESSAGES, last=100) == MESSAGES


def test_nothing_in_range_is_empty_and_last_below_one_is_an_error():
    assert select_tuples(MESSAGES, episodes=(7, 9)) == []
    with pytest.raises(TransferError, match="last must be >= 1, got 0"):
        select_tuples(MESSAGES, last=0)


def test_read_experience_uses_the_filter(tmp_path):
    from keepaway_sim import TaskConfig
    from transfer_tools.experience.collect import FixedPolicy, play
    from transfer_tools.experience.table import read_experience, write_experience
    task = TaskConfig()
    table = play(task, [FixedPolicy(task, "hand_coded")], seed=1, rows=200,
                 record=True).experience
    write_experience(tmp_path / "exp", table)
    got = read_experience(tmp_path / "exp", "keeper_1", (2, 6), 15)
    rows = [SimpleNamespace(episode=int(e), cycle=int(c))
            for a, e, c in zip(table.agent, table.episode, table.cycle) if a == "keeper_1"]
    want = select_tuples(rows, (2, 6), 15)
    assert len(want) == 15
    assert list(zip(got.episode.tolist(), got.cycle.tolist())) == key(want)
