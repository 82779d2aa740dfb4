"""Recorded tuples with NaN/Inf numbers or out-of-range actions are an error that counts them,
never silently dropped (issue 13)."""
import math

import pytest

from transfer_tools.errors import TransferError
from transfer_tools.experience.table import from_messages


def tuple_(i, **change):
    msg = dict(stamp=dict(sec=i, nanosec=0), agent="keeper_0", episode=0, cycle=i, task="3v2",
               num_keepers=3, num_takers=2, region_size_m=20.0, representation="cmac",
               state=[1.0] * 13, action=i % 3, reward=1, terminal=False,
               q_values=[1.0, 2.0, 3.0], q_chosen=1.0)
    msg.update(change)
    return msg


def test_good_tuples_pass():
    table = from_messages([tuple_(i) for i in range(5)] + [tuple_(
        5, terminal=True, state=[], action=-1, q_values=[], q_chosen=math.nan)])
    assert len(table) == 6


@pytest.mark.parametrize("change,message", [
    (dict(state=[math.nan] * 13), "NaN or infinite state"),
    (dict(state=[math.inf] + [1.0] * 12), "NaN or infinite state"),
    (dict(q_values=[1.0, math.nan, 2.0]), "NaN or infinite Q-value"),
    (dict(q_values=[1.0, -math.inf, 2.0]), "NaN or infinite Q-value"),
    (dict(q_chosen=math.inf), "infinite q_chosen"),
    (dict(action=3), "action 3, valid 0..2"), (dict(action=-1), "action -1"),
    (dict(reward=-5), "negative reward"), (dict(state=[]), "without a state")])
def test_bad_tuples_are_counted_and_refused(change, message):
    msgs = [tuple_(i) for i in range(10)]
    msgs[4].update(change)
    msgs[7].update(change)
    with pytest.raises(TransferError, match=message) as exc:
        from_messages(msgs, "bag.mcap")
    assert "2 of 10 experience tuples are invalid" in str(exc.value)
    assert "tuple 4 (keeper_0, episode 0)" in str(exc.value)
