"""The replay's pure core: which messages, in which order, at which simulated time and pace."""
from __future__ import annotations

import math

import pytest

from transfer_tools.bag import BagError, BagReader, BagWriter
from transfer_tools.replay.schedule import (
    CYCLE_NS, EpisodeSpan, Pacer, ReplayOptions, ReplayProgress, clock_time_ns, episode_at,
    episode_spans, plan_replay, schedule,
)

CLOCK, EPISODES, DECISION = "/clock", "/keepaway/episodes", "/keepaway/keeper_0/decision"
TYPES = {CLOCK: "rosgraph_msgs/msg/Clock", EPISODES: "keepaway_msgs/msg/EpisodeSummary",
         DECISION: "keepaway_msgs/msg/Decision"}


def stamp(cycles: int) -> dict:
    return {"sec": cycles // 10, "nanosec": cycles % 10 * CYCLE_NS}


def write_game(path, with_clock: bool = True, with_summaries: bool = True):
    """Messages in the simulator's order: episode 0 ends at cycle 3, episode 1 at cycle 5.

    Log times advance 1 us per message, unrelated to simulated time. Returns the expected
    (topic, simulated cycles, episode) of every message in bag order.
    """
    w, log, expected = BagWriter(path), [0], []

    def put(topic, msg, cycles, episode):
        log[0] += 1000
        w.write(topic, msg, log[0], type_name=TYPES[topic])
        expected.append((topic, cycles, episode))

    decisions = {0: (0, 0), 1: (0, 1), 2: (0, 2), 3: (1, 0), 4: (1, 1)}
    ends = {3: (0, 3), 5: (1, 2)}
    for total in range(7):
        sim = max(total, 1)  # the first decision comes before the first /clock
        if total and with_clock:
            put(CLOCK, {"clock": stamp(total)}, total, 0 if total <= 3 else 1 if total <= 5
                else 2)
        if total in ends and with_summaries:
            ep, duration = ends[total]
            put(EPISODES, {"stamp": stamp(total), "episode": ep, "duration_cycles": duration,
                           "end_reason": 1, "total_cycles": total}, sim, ep)
        if total in decisions:
            ep, cycle = decisions[total]
            put(DECISION, {"episode": ep, "cycle": cycle, "agent": "keeper_0"}, sim, ep)
    w.close()
    return expected


@pytest.fixture
def game_bag(tmp_path):
    path = tmp_path / "game.mcap"
    return path, write_game(path)


def items(path, **options):
    return list(schedule(plan_replay(BagReader(path), ReplayOptions(**options))))


def test_every_message_in_bag_order_timed_by_the_latest_clock(game_bag):
    path, expected = game_bag
    got = items(path)
    assert [(i.topic, i.sim_ns // CYCLE_NS) for i in got] == [(t, c) for t, c, _ in expected]
    assert [i.index for i in got] == list(range(len(expected)))
    raw = [m.data for m in BagReader(path).messages(decode=False)]
    assert [i.data for i in got] == raw  # the recorded bytes, untouched
    assert {i.type_name for i in got} == set(TYPES.values())


def test_topic_filter_keeps_clock_timing_without_publishing_clock(game_bag):
    path, expected = game_bag
    got = items(path, topics=(DECISION,))
    assert [(i.topic, i.sim_ns // CYCLE_NS) for i in got] == \
        [(t, c) for t, c, _ in expected if t == DECISION]


def test_unknown_topic_and_empty_ranges_are_rejected(game_bag):
    path, _ = game_bag
    with pytest.raises(BagError, match=r"no topic /nope in the bag; topics: /clock, "):
        items(path, topics=("/nope",))
    with pytest.raises(BagError, match="empty episode range 2..1"):
        items(path, first_episode=2, last_episode=1)


def test_simulated_time_bounds_are_inclusive(game_bag):
    path, expected = game_bag
    got = items(path, start_s=0.2, end_s=0.4)
    assert [(i.topic, i.sim_ns // CYCLE_NS) for i in got] == \
        [(t, c) for t, c, _ in expected if 2 <= c <= 4]


def test_episode_bounds_use_own_field_then_the_summaries(game_bag):
    path, expected = game_bag
    got = items(path, first_episode=1, last_episode=1)
    assert [(i.topic, i.sim_ns // CYCLE_NS, i.episode) for i in got] == \
        [e for e in expected if e[2] == 1]
    # at cycle 3 episode 0 ends (its clock, its summary) and episode 1 starts (the decision)
    assert got[0][1:2] == (DECISION,) and got[0].sim_ns == 3 * CYCLE_NS
    assert [i.topic for i in items(path, first_episode=2)] == [CLOCK]


def test_episode_spans_from_the_summaries(game_bag):
    path, _ = game_bag
    spans = episode_spans(BagReader(path))
    assert [(s.episode, s.start_ns, s.end_ns) for s in spans] == \
        [(0, 0, 3 * CYCLE_NS), (1, 3 * CYCLE_NS, 5 * CYCLE_NS)]
    # a span holds its start (the first state's time); where an end and the next start meet
    # (bags stamped before the end cycle got its own time) the earlier episode has it
    assert [episode_at(spans, c * CYCLE_NS) for c in (0, 1, 3, 4, 5, 6)] == [0, 0, 0, 1, 1, 2]
    apart = [EpisodeSpan(0, 0, 3 * CYCLE_NS, 3, 1), EpisodeSpan(1, 4 * CYCLE_NS, 6 * CYCLE_NS,
                                                                2, 1)]
    assert [episode_at(apart, c * CYCLE_NS) for c in (3, 4, 6, 7)] == [0, 1, 1, 2]


def test_episode_bounds_without_summaries_need_own_episode_fields(tmp_path):
    path = tmp_path / "nosummaries.mcap"
    write_game(path, with_summaries=False)
    with pytest.raises(BagError, match="episode bounds need the episode summaries "
                                       r"\(/keepaway/episodes\) for /clock"):
        items(path, first_episode=1)
    got = items(path, topics=(DECISION,), first_episode=1)
    assert [i.episode for i in got] == [1, 1]


def test_bag_without_clock_is_timed_by_log_time(tmp_path):
    path = tmp_path / "noclock.mcap"
    write_game(path, with_clock=False)
    got = items(path)
    assert [i.sim_ns for i in got] == [m.log_time_ns for m in BagReader(path).messages()]


def test_clock_time_of_serialized_clock(game_bag):
    path, _ = game_bag
    clocks = [m for m in BagReader(path).messages(CLOCK)]
    assert [clock_time_ns(m.data) for m in clocks] == \
        [m.message.clock.sec * 10 ** 9 + m.message.clock.nanosec for m in clocks]


def test_pacer_rate_fast_and_pause():
    pacer = Pacer(2.0)
    assert pacer.wait_s(10 * 10 ** 9, now=100.0) == 0.0  # the first message anchors
    assert pacer.wait_s(11 * 10 ** 9, now=100.2) == pytest.approx(0.3)
    assert pacer.pause(100.2) and not pacer.pause(100.3)
    assert pacer.wait_s(11 * 10 ** 9, now=100.4) == math.inf
    assert pacer.resume(101.2) and not pacer.resume(101.3)
    assert pacer.wait_s(11 * 10 ** 9, now=101.2) == pytest.approx(0.3)  # shifted by the pause
    pacer.restart()
    assert pacer.wait_s(50 * 10 ** 9, now=200.0) == 0.0
    fast = Pacer(None)
    assert fast.wait_s(0, 0.0) == fast.wait_s(10 ** 12, 0.0) == 0.0
    with pytest.raises(ValueError, match="rate must be > 0"):
        Pacer(0.0)


def test_progress_counts_messages_time_and_episode_ends(game_bag):
    path, _ = game_bag
    progress = ReplayProgress()
    for item in items(path, first_episode=0):
        progress.add(item)
    assert progress.line() == ("13 messages, simulated time 0.6 s, episode 2, "
                               "2 episode ends")
