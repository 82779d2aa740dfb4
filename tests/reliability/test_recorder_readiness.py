"""The recorder is ready only once every topic it is asked to record (standard or not) has a
matched publisher, says so once, and on a stop keeps recording while publishers flush; the
simulator with wait_recorder does not start before (issue 13). In-process, with stand-ins for
the rclpy node and entities: the logic, not DDS (tests/nodes/test_recorder.py runs it for real)."""
from types import SimpleNamespace

import pytest

from keepaway_sim.ros import simulator_node
from transfer_tools.ros import recorder_node as R


class Entity:
    """A subscription or publisher stand-in with matched counts the test sets."""

    def __init__(self, topic: str, publishers: int = 0, subscribers: int = 0):
        self.topic_name = topic
        self.publishers, self.subscribers = publishers, subscribers
        self.sent = []

    def get_publisher_count(self) -> int:
        return self.publishers

    def get_subscription_count(self) -> int:
        return self.subscribers

    def publish(self, msg) -> None:
        self.sent.append(msg.data)


class Node:
    """What RecorderNode and Readiness use of an rclpy node."""

    def __init__(self):
        self.subs: dict[str, Entity] = {}
        self.graph: list[tuple[str, list[str]]] = []
        self.pubs: list[Entity] = []
        self.logged: list[str] = []

    def get_publishers_info_by_topic(self, topic):
        return []

    def create_subscription(self, msg_type, topic, callback, qos, raw=False):
        self.subs[topic] = Entity(topic)
        return self.subs[topic]

    def create_publisher(self, msg_type, topic, qos):
        self.pubs.append(Entity(topic))
        return self.pubs[-1]

    def get_topic_names_and_types(self):
        return self.graph

    def get_logger(self):
        return SimpleNamespace(info=self.logged.append, warning=self.logged.append)


def recorder(topics=(), **cfg):
    node = Node()
    params = SimpleNamespace(config=R.RecorderConfig(topics=tuple(topics), **cfg),
                             handle=lambda *a, **k: None)
    return R.RecorderNode(node, params, writer=None), node


def test_ready_needs_every_standard_topic_matched():
    rec, node = recorder()
    assert set(rec.asked) == set(R.standard_topics("3v2")) and len(rec.asked) == 12
    assert len(rec.unmatched()) == 12
    for topic, sub in node.subs.items():
        if topic != "/keepaway/keeper_2/experience":
            sub.publishers = 1
    assert rec.unmatched() == ["/keepaway/keeper_2/experience: no publisher matched"]
    node.subs["/keepaway/keeper_2/experience"].publishers = 1
    assert rec.unmatched() == []


def test_an_asked_topic_of_unknown_type_holds_readiness_until_it_is_published():
    extra = "/test_extra/chatter"
    rec, node = recorder(topics=("/keepaway/episodes", extra))
    ready = R.Readiness(rec, node)
    node.subs["/keepaway/episodes"].publishers = 1
    assert rec.unmatched() == [f"{extra}: not published yet (type unknown)"]
    assert not ready.check() and node.pubs[0].sent == []
    node.graph = [(extra, ["std_msgs/msg/String"]), ("/other", ["std_msgs/msg/String"])]
    assert [s.topic_name for s in rec.discover()] == [extra]  # only what was asked for
    assert rec.unmatched() == [f"{extra}: no publisher matched"] and not ready.check()
    node.subs[extra].publishers = 1
    assert ready.check() and ready.check()
    assert len(node.pubs[0].sent) == 1 and extra in node.pubs[0].sent[0]  # said once


def test_the_ready_topic_itself_is_never_recorded():
    rec, node = recorder()
    from keepaway_sim.ros.topics import RECORDER_READY
    node.graph = [(RECORDER_READY, ["std_msgs/msg/String"]),
                  ("/keepaway/x", ["std_msgs/msg/String"])]
    assert [s.topic_name for s in rec.discover()] == ["/keepaway/x"]


class Loop:
    """spin_once runs a step of the world: publishers leave after some spins."""

    def __init__(self, rec, node, leave_after: int):
        self.node, self.spins, self.leave_after = node, 0, leave_after

    def spin_once(self, timeout_s):
        self.spins += 1
        if self.spins >= self.leave_after:
            for sub in self.node.subs.values():
                sub.publishers = 0


def test_a_stopped_recorder_records_until_the_publishers_are_gone():
    rec, node = recorder(drain_timeout_s=3600.0)
    for sub in node.subs.values():
        sub.publishers = 1
    loop = Loop(rec, node, leave_after=5)
    R.drain(rec, loop, stop=[True])
    assert loop.spins == 5 and rec.publishers_left() == 0


def test_drain_ends_at_a_second_signal_or_without_publishers_or_at_its_timeout():
    rec, node = recorder(drain_timeout_s=3600.0)
    stop = [True]
    for sub in node.subs.values():
        sub.publishers = 1

    class Signalled(Loop):
        def spin_once(self, timeout_s):
            super().spin_once(timeout_s)
            stop.append(True)  # the user pressed Ctrl-C again

    loop = Signalled(rec, node, leave_after=10**9)
    R.drain(rec, loop, stop)
    assert loop.spins == 1
    rec0, node0 = recorder(drain_timeout_s=0.0)
    for sub in node0.subs.values():
        sub.publishers = 1
    loop = Loop(rec0, node0, leave_after=10**9)
    R.drain(rec0, loop, [True])
    assert loop.spins == 0  # drain_timeout_s 0: stop at once
    rec1, node1 = recorder(drain_timeout_s=3600.0)  # nobody publishes: nothing to wait for
    loop = Loop(rec1, node1, leave_after=10**9)
    R.drain(rec1, loop, [True])
    assert loop.spins == 0


def sim_stand_in(wait_recorder: bool, ready):
    cfg = simulator_node.SimConfig(min_subscribers=2, wait_recorder=wait_recorder)
    return SimpleNamespace(
        cfg=cfg, recorder_ready=ready,
        state_pubs=[Entity(f"/keepaway/keeper_{k}/state", subscribers=2) for k in range(3)],
        clock_pub=Entity("/clock", subscribers=1), episode_pub=Entity("/e", subscribers=1),
        field_pub=Entity("/f", subscribers=1),
        decision_subs=[Entity(f"/keepaway/keeper_{k}/decision", publishers=1)
                       for k in range(3)])


@pytest.mark.parametrize("wait_recorder,ready,connected", [
    (False, None, True), (True, None, False), (True, '{"topics": []}', True)])
def test_the_simulator_waits_for_the_recorders_word_when_asked(wait_recorder, ready, connected):
    sim = sim_stand_in(wait_recorder, ready)
    assert simulator_node.SimulatorNode.keepers_connected(sim) is connected
    missing = simulator_node.SimulatorNode.missing(sim)
    assert (missing == []) is connected
    if not connected:
        assert missing == ["the recorder: not ready (it has not matched every topic it "
                           "records; its log says which)"]


def test_bringup_makes_the_simulator_wait_for_its_recorder(tmp_path):
    from keepaway_sim.ros import bringup
    for record, expect in ((["--record"], True), ([], False)):
        args = bringup.parse_args(["--hours", "1", "--out", str(tmp_path / "run"), *record])
        sim, _, _ = bringup.make_children(args)
        assert simulator_node.parse_args(sim.args).wait_recorder is expect


def test_the_simulator_ends_only_once_everything_is_acknowledged_or_says_what_is_not():
    from keepaway_sim.ros.sim_loop import SimLoop
    waited = []

    class Pub(Entity):
        def __init__(self, topic, acked):
            super().__init__(topic)
            self.acked = acked

        def wait_for_all_acked(self, timeout):
            waited.append(timeout.nanoseconds)
            return self.acked

    node = Node()
    sim = SimpleNamespace(state_pubs=[Pub("/keepaway/keeper_0/state", True)],
                          episode_pub=Pub("/keepaway/episodes", False),
                          clock_pub=Pub("/clock", True), field_pub=Pub("/keepaway/field", True),
                          node=node)
    unacked = SimLoop.wait_acked(SimpleNamespace(sim=sim), 60.0)
    assert unacked == ["/keepaway/episodes"]
    assert "not acknowledged by every reader within 60 s" in node.logged[-1]
    assert len(waited) == 4 and all(0 < ns <= 60e9 for ns in waited)  # one shared bound


def test_bringup_reports_what_the_simulator_could_not_get_acknowledged(tmp_path, capsys):
    from keepaway_sim.ros import bringup
    args = bringup.parse_args(["--hours", "1", "--out", str(tmp_path / "run")])
    end = {"durations": [10, 20], "total_cycles": 30, "unacknowledged": ["/clock"]}
    s = bringup.summarize(args, SimpleNamespace(end=end, episodes=[]), [], [0], None, [], False)
    assert s["unacknowledged"] == ["/clock"]
    bringup.print_summary(s)
    assert "not acknowledged by every reader at the end: /clock" in capsys.readouterr().out


def test_bringups_recorder_does_not_drain_the_launchs_does(tmp_path):
    from keepaway_sim.ros import bringup
    args = bringup.parse_args(["--hours", "1", "--record", "--out", str(tmp_path / "run")])
    for drain, expect in ((None, 0.0), (15.0, 15.0)):
        kw = {} if drain is None else {"recorder_drain_s": drain}
        _, _, rec = bringup.make_children(args, **kw)
        assert R.parse_args(rec.args).drain_timeout_s == expect
