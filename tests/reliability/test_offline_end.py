"""The offline keeper's ending (non-ROS core): it trains only on every tuple the replay counted,
and gives up, instead of waiting forever or half-training, when the replay fails (issue 13)."""
from keeper_agents.ros.offline_keeper import EndWatch

TOPIC = "/keepaway/keeper_0/experience"


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def watch(idle=5.0, grace=2.0):
    clock = Clock()
    return EndWatch([TOPIC], idle, grace, clock), clock


def test_replay_that_never_starts_is_reported_after_the_idle_timeout():
    w, clock = watch()
    clock.t += 4.9
    assert w.verdict() is None
    clock.t += 0.2
    train, why = w.verdict()
    assert not train and "no experience tuple in 5 s" in why


def test_replay_dying_halfway_is_not_trained_on():
    w, clock = watch()
    for _ in range(49):
        w.tuple_arrived(TOPIC)
        clock.t += 0.01
    clock.t += 5.1
    train, why = w.verdict()
    assert not train and "49 tuples" in why and "end marker" in why


def test_end_marker_with_every_tuple_trains():
    w, clock = watch()
    for _ in range(3):
        w.tuple_arrived(TOPIC)
    w.end_marker({TOPIC: 3, "/other": 7})
    assert w.verdict() == (True, "end marker")


def test_end_marker_counting_missing_tuples_waits_the_grace_then_fails():
    w, clock = watch()
    w.tuple_arrived(TOPIC)
    w.end_marker({TOPIC: 100})
    clock.t += 1.0
    assert w.verdict() is None
    w.tuple_arrived(TOPIC)
    clock.t += 1.5
    train, why = w.verdict()
    assert not train and "counted 100 tuples, 2 arrived" in why


def test_without_an_idle_timeout_it_keeps_waiting():
    w, clock = watch(idle=0.0)
    clock.t += 1e6
    assert w.verdict() is None
