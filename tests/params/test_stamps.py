"""Issue 12 item 8: every state has its own stamp, one state per keeper per /clock tick, and
/clock and the states agree (realtime and lockstep)."""
from __future__ import annotations

import threading

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]

CYCLE_NS = 100_000_000


def ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.mark.parametrize("mode", ["realtime", "lockstep"])
def test_each_state_has_its_own_stamp_and_clock_agrees(procs, ros_node, mode):
    from keepaway_msgs.msg import AgentState, EpisodeSummary
    from rosgraph_msgs.msg import Clock
    from visualization_msgs.msg import MarkerArray

    from keepaway_sim.ros import topics as T
    lock = threading.Lock()
    got = {"clock": [], "episodes": [], **{k: [] for k in range(3)}}

    def keep(key, f):
        def cb(msg):
            with lock:
                got[key].append(f(msg))
        return cb
    subs = [ros_node.create_subscription(Clock, T.CLOCK, keep("clock", lambda m: ns(m.clock)),
                                         T.READER_QOS),
            ros_node.create_subscription(EpisodeSummary, T.EPISODES,
                                         keep("episodes", lambda m: ns(m.stamp)), T.READER_QOS),
            ros_node.create_subscription(MarkerArray, T.FIELD, lambda m: None, T.READER_QOS)]
    for k in range(3):
        subs.append(ros_node.create_subscription(
            AgentState, T.state_topic(T.agent_name(k)),
            keep(k, lambda m: (ns(m.stamp), m.episode, m.cycle, m.end_reason)), T.READER_QOS))
    procs.keepers("--policy", "hand_coded", "--min-subscribers", "1")
    # --min-subscribers 2: the run starts once this test reads every topic too
    sim = procs.sim("--mode", mode, "--cycle-ms", "20", "--episodes", "3", "--seed", "3",
                    "--min-subscribers", "2", "--field-every", "1")
    end = sim.result(300)
    with lock:
        clock, episodes = list(got["clock"]), list(got["episodes"])
        states = {k: list(got[k]) for k in range(3)}
    n = end["total_cycles"] + end["episodes"]  # every cycle, plus each episode's end cycle
    assert len(clock) == n and clock == [i * CYCLE_NS for i in range(n)]
    for k in range(3):
        stamps = [s[0] for s in states[k]]
        assert stamps == clock, f"keeper_{k}: states and /clock disagree"
    ends = [s for s in states[0] if s[3]]
    assert len(ends) == 3 and [s[0] for s in ends] == episodes
    firsts = [s for s in states[0] if s[2] == 0]
    assert [s[1] for s in firsts] == [0, 1, 2]
    # the next episode starts the cycle after the terminal states
    assert [f[0] for f in firsts[1:]] == [e[0] + CYCLE_NS for e in ends[:2]]
    for s in subs:
        ros_node.destroy_subscription(s)
