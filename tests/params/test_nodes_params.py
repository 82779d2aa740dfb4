"""Every node's settings are declared ROS parameters (issue 12 item 3), checked from outside
through the parameter services `ros2 param` uses: descriptors, -p and --params-file, flag
precedence, read-only rejected with a reason, bad values rejected while the node keeps running,
a changeable parameter changes what the node does, and a dump loads back into a new node."""
from __future__ import annotations

import math
import threading

import pytest
import yaml

from keepaway_sim.ros.node_params import Rule, fields_of, ros_type
from node_procs import KEEPER, RECORDER, SIM
from param_client import RemoteParams, wait_for

pytestmark = [pytest.mark.ros, pytest.mark.slow]
REPLAY, OFFLINE = "transfer_tools.ros.replay_node", "keeper_agents.ros.offline_keeper"


def check_declared(client: RemoteParams, cls, rules: dict, kinds=None) -> None:
    """Every config field is a parameter with its type, description and read_only."""
    names = client.names()
    fields = fields_of(cls, rules, kinds)
    assert {f.name for f in fields} <= set(names)
    described = client.describe([f.name for f in fields])
    for f in fields:
        d = described[f.name]
        assert d.type == ros_type(f.kind), f.name
        assert d.description == f.description and len(d.description) > len(f.name), f.name
        assert d.read_only == (not rules.get(f.name, Rule()).changeable), f.name
        if f.kind == "float" and (f.rule.lo is not None):
            assert d.floating_point_range[0].from_value == f.rule.lo, f.name


def rejected(client: RemoteParams, name: str, value, words: str) -> None:
    ok, reason = client.set(name, value)
    assert not ok and words in reason, (name, value, reason)


def round_trip(client: RemoteParams, tmp_path, stop, start_again, skip=()) -> None:
    """Dump, stop() the node, start a new one from the dump (start_again(file) ->
    RemoteParams), compare every parameter."""
    dump = client.dump()
    path = tmp_path / f"{client.name.strip('/')}.dump.yaml"
    path.write_text(dump)
    want = yaml.safe_load(dump)[f"/{client.name.strip('/')}"]["ros__parameters"]
    stop()
    again = start_again(path)
    names = [n for n in want if n not in skip]
    assert again.get(names) == {n: want[n] for n in names}


def stopper(*procs):
    def stop():
        for p in procs:
            p.send_signal(2)
            p.wait(60)
    return stop


def test_simulator(procs, ros_node, tmp_path):
    from rosgraph_msgs.msg import Clock

    from keepaway_sim.ros import topics as T
    from keepaway_sim.ros.simulator_node import RULES, SimConfig
    clocks = []
    ros_node.create_subscription(Clock, T.CLOCK, clocks.append, T.READER_QOS)
    procs.keepers("--policy", "hand_coded")
    f = tmp_path / "sim.yaml"
    f.write_text("/keepaway_simulator:\n  ros__parameters:\n    cycle_ms: 60000.0\n"
                 "    seed: 9\n")
    procs.sim("--seed", "5", "--episodes", "100000", "--ros-args", "--params-file", str(f),
              "-p", "mode:=realtime", "-p", "field_every:=0")
    # it serves requests once it runs (before: JIT warm-up, waiting for the keepers)
    wait_for(lambda: len(clocks) >= 1, 600, "the first cycle")
    sim = RemoteParams(ros_node, "keepaway_simulator")
    check_declared(sim, SimConfig, RULES)
    assert sim.get(["seed", "mode", "cycle_ms", "field_every"]) == {
        "seed": 5, "mode": "realtime", "cycle_ms": 60000.0, "field_every": 0}  # flag wins
    rejected(sim, "task", "4v3", "read-only")
    rejected(sim, "seed", 1, "read-only")
    for bad in (math.nan, math.inf, 0.0, -1.0):
        rejected(sim, "cycle_ms", bad, "cycle_ms")
    rejected(sim, "cycle_ms", 50, "type")
    rejected(sim, "field_every", -1, "out of range")
    assert len(clocks) < 5  # one cycle a minute
    assert sim.set("cycle_ms", 10.0) == (True, "")
    wait_for(lambda: len(clocks) >= 40, 120, "cycles at the new pace")  # the tick under way too
    assert sim.get(["cycle_ms"]) == {"cycle_ms": 10.0}
    round_trip(sim, tmp_path, stopper(procs.children[-1]),
               lambda path: (procs.sim("--ros-args", "--params-file", str(path)),
                             RemoteParams(ros_node, "keepaway_simulator"))[1])


def test_lockstep_simulator_rejects_cycle_ms_with_a_reason(procs, ros_node):
    from rosgraph_msgs.msg import Clock

    from keepaway_sim.ros import topics as T
    clocks = []
    ros_node.create_subscription(Clock, T.CLOCK, clocks.append, T.READER_QOS)
    procs.keepers("--policy", "hand_coded")
    procs.sim("--episodes", "100000", "--wait-keepers", "600")
    wait_for(lambda: len(clocks) >= 1, 600, "the first cycle")
    sim = RemoteParams(ros_node, "keepaway_simulator")
    rejected(sim, "cycle_ms", 50.0, "realtime mode only")
    assert sim.set("decision_timeout_s", 2.5) == (True, "")
    assert sim.get(["decision_timeout_s", "cycle_ms"]) == {"decision_timeout_s": 2.5,
                                                           "cycle_ms": 100.0}


def test_keeper(procs, ros_node, tmp_path):
    from keepaway_msgs.msg import Experience

    from keepaway_sim.ros import topics as T
    from keeper_agents.ros.keeper_node import RULES, KeeperConfig
    from keepaway_sim.ros.param_files import render
    lock = threading.Lock()
    used = []

    def on_exp(msg):
        with lock:
            used.append(msg.representation)
    ros_node.create_subscription(Experience, T.experience_topic("keeper_0"), on_exp,
                                 T.READER_QOS)
    shipped = tmp_path / "keeper.yaml"
    shipped.write_text(render("keeper.yaml"))
    k0 = procs.start("keeper_0", KEEPER, "--no-save-on-exit",
                     "--ros-args", "--params-file", str(shipped), "-p", "representation:=rbf")
    procs.keeper(1, "--policy", "hand_coded")
    procs.keeper(2, "--policy", "hand_coded")
    keeper = RemoteParams(ros_node, "keeper_0")
    check_declared(keeper, KeeperConfig, RULES)
    assert keeper.get(["agent", "representation", "learn"]) == {
        "agent": "keeper_0", "representation": "rbf", "learn": True}
    rejected(keeper, "agent", "keeper_1", "read-only")
    rejected(keeper, "task", "4v3", "read-only")
    rejected(keeper, "representation", "nope", "nope")
    rejected(keeper, "params", '{"bogus": 1}', "bogus")
    rejected(RemoteParams(ros_node, "keeper_1"), "representation", "rbf", "policy")
    procs.sim("--hours", "2", "--field-every", "0")
    wait_for(lambda: len(used) >= 20, 300, "experience of keeper_0")
    with lock:
        assert set(used) == {"rbf"}  # -p representation:=rbf acts with rbf
    assert keeper.set("representation", "cmac") == (True, "")
    wait_for(lambda: used[-1] == "cmac", 300, "experience of the swapped-in cmac")
    assert keeper.get(["representation"]) == {"representation": "cmac"}
    assert keeper.set("learn", False) == (True, "")
    assert k0.poll() is None
    round_trip(keeper, tmp_path, stopper(*procs.children[1:], k0), lambda path: (
        procs.start("keeper_0b", KEEPER, "--ros-args", "--params-file", str(path)),
        RemoteParams(ros_node, "keeper_0"))[1])


def test_recorder(procs, ros_node, tmp_path):
    from std_msgs.msg import String

    from transfer_tools.ros.recorder_node import RULES, RecorderConfig
    rec = procs.start("recorder", RECORDER, "-o", str(tmp_path / "a.mcap"), "--ros-args",
                      "-p", "discover_every_s:=3600.0", "-p", "compression:=none")
    client = RemoteParams(ros_node, "keepaway_recorder")
    check_declared(client, RecorderConfig, RULES)
    assert client.get(["output", "compression", "discover_every_s"]) == {
        "output": str(tmp_path / "a.mcap"), "compression": "none", "discover_every_s": 3600.0}
    rejected(client, "compression", "zstd", "read-only")
    rejected(client, "discover_every_s", math.nan, "discover_every_s")
    rejected(client, "discover_every_s", 0.0, "out of range")
    pub = ros_node.create_publisher(String, "/keepaway/params_test", 10)
    assert client.set("discover_every_s", 0.05) == (True, "")
    wait_for(lambda: pub.get_subscription_count() >= 1, 120, "the recorder to find the topic")
    round_trip(client, tmp_path, stopper(rec), lambda path: (
        procs.start("recorder2", RECORDER, "-o", str(tmp_path / "b.mcap"), "--ros-args",
                    "--params-file", str(path)),
        RemoteParams(ros_node, "keepaway_recorder"))[1], skip=("output",))


def write_clock_bag(path, n: int = 50) -> None:
    from transfer_tools.bag import BagWriter
    with BagWriter(path) as w:
        for i in range(n):
            t = i * 100_000_000
            w.write("/clock", {"clock": {"sec": t // 10**9, "nanosec": t % 10**9}}, t,
                    type_name="rosgraph_msgs/msg/Clock")


def test_replay(procs, ros_node, tmp_path):
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from transfer_tools.ros.replay_node import END_TOPIC, RULES, ReplayConfig
    bag = tmp_path / "clock.mcap"
    write_clock_bag(bag)
    ends = []
    ros_node.create_subscription(String, END_TOPIC, ends.append,
                                 QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    replay = procs.start("replay", REPLAY, "--ros-args", "-p", f"bag:={bag}",
                         "-p", "rate:=0.000001", "-p", "progress_every_s:=0.0")
    client = RemoteParams(ros_node, "keepaway_replay")
    check_declared(client, ReplayConfig, RULES)
    assert client.get(["bag", "rate", "fast"]) == {"bag": str(bag), "rate": 1e-6, "fast": False}
    rejected(client, "bag", "x.mcap", "read-only")
    rejected(client, "rate", 0.0, "out of range")
    rejected(client, "rate", math.nan, "rate")
    assert client.set("loop", True) == (True, "")
    dump = tmp_path / "replay.dump.yaml"
    dump.write_text(client.dump())
    assert ends == []  # stalled at one message per 1e5 s
    assert client.set("fast", True) == (True, "")
    wait_for(lambda: ends, 120, "the end of a pass at the new pace")
    replay.send_signal(2)
    replay.wait(60)
    want = yaml.safe_load(dump.read_text())["/keepaway_replay"]["ros__parameters"]
    procs.start("replay2", REPLAY, "--ros-args", "--params-file", str(dump))
    again = RemoteParams(ros_node, "keepaway_replay")
    assert again.get(list(want)) == want


def test_offline_keeper(procs, ros_node, tmp_path):
    from keeper_agents.ros.offline_keeper import KINDS, RULES, OfflineConfig
    procs.start("offline", OFFLINE, "--agent", "keeper_1", "--ros-args",
                "-p", "target:=nn", "-p", "agents:=[keeper_2]", "-p", "last:=40")
    client = RemoteParams(ros_node, "offline_keeper_1")
    check_declared(client, OfflineConfig, RULES, KINDS)
    assert client.get(["agents", "target", "last", "episodes"]) == {
        "agents": ["keeper_1"], "target": "nn", "last": 40, "episodes": ""}
    rejected(client, "method", "task", "read-only")
    rejected(client, "end_grace_s", -1.0, "out of range")
    rejected(client, "idle_timeout_s", math.inf, "idle_timeout_s")
    assert client.set("end_grace_s", 3.0) == (True, "")
    round_trip(client, tmp_path, stopper(procs.children[-1]), lambda path: (
        procs.start("offline2", OFFLINE, "--ros-args", "--params-file", str(path),
                    "-r", "__node:=offline_keeper_1"),  # a dump is keyed by the node's name
        RemoteParams(ros_node, "offline_keeper_1"))[1])
