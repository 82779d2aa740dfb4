"""`ros2 run keepaway recorder`: record topics to a rosbag2 bag with MCAP storage (issue 5).

Raw subscriptions (the CDR bytes as they came off the wire) written by transfer_tools.bag's
BagWriter, with the publishers' offered QoS as channel metadata. Default: every /keepaway topic
and /clock (the task's standard topics subscribed at once, others as they are discovered).
The output is a bag directory (`-o DIR`: DIR/metadata.yaml, DIR/DIR_0.mcap) or `-o X.mcap`
with metadata.yaml beside it; an existing bag is never replaced.
Readiness: once every topic it is asked to record (--topics, or the task's standard topics) has
a subscription matched with a publisher, the recorder says so on /keepaway_recorder/ready (latched
std_msgs/String, JSON {"topics": [...]}); a simulator run with --wait-recorder starts only then.
SIGINT/SIGTERM: keep taking messages until the publishers of the recorded topics are gone (they
flush what they sent first) or --drain-timeout passes (a second signal: at once), take what is
still queued, close the file. After SIGKILL: `recover` the bag.
A failed write (disk full): the bag is cut back to its last complete chunk and finished, the
error is printed and the exit status is 1.
"""

from __future__ import annotations

import argparse
import importlib
import math
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from keepaway_sim.ros.node_params import Rule, config_from_flags, explicit_flags
from keepaway_sim.ros.node_start import parse_node_flags, start_node


@dataclass(frozen=True)
class RecorderConfig:
    """What the recorder is run with."""

    output: str = ""
    """bag directory, or X.mcap (metadata.yaml beside it); "" = bags/keepaway_<UTC time>
    (the parameter says which)"""
    topics: tuple[str, ...] = ()
    """exact topics to record; () = every /keepaway topic and /clock"""
    task: str = "3v2"
    """task whose standard topics are subscribed before they are discovered"""
    chunk_size: int = 512 * 1024
    """uncompressed bytes per chunk"""
    compression: str = "zstd"
    """zstd or none"""
    discover_every_s: float = 0.5
    """how often to look for new topics"""
    drain_timeout_s: float = 15.0
    """after SIGINT/SIGTERM, keep recording up to this long while publishers of the recorded
    topics are still there (they may be flushing their last messages); 0: stop at once"""


NODE = "keepaway_recorder"
RULES = {
    "chunk_size": Rule(lo=1, hi=2**31 - 1),
    "compression": Rule(choices=("zstd", "none")),
    "discover_every_s": Rule(lo=0.001, hi=3600.0, changeable=True),
    "drain_timeout_s": Rule(lo=0.0, hi=3600.0),
}


def build_parser() -> argparse.ArgumentParser:
    """The command-line flags: shorthands for the node's ROS parameters of the same names."""
    d = RecorderConfig()
    p = argparse.ArgumentParser(
        prog="recorder", description=__doc__.splitlines()[0],
        epilog="Every flag sets the ROS parameter named in brackets; --ros-args -p NAME:=VALUE "
               "and --params-file FILE set them too (an explicit flag wins).")
    p.add_argument("--output", "-o", help="bag directory, or X.mcap with metadata.yaml beside it [output]")
    p.add_argument("--topics", nargs="*", help="topics to record (default: /keepaway/* and "
                                                "/clock) [topics, space-separated]")
    p.add_argument("--task", help=f"task whose standard topics to expect [task] "
                                  f"(default {d.task})")
    p.add_argument("--chunk-size", type=int, help=f"bytes per chunk [chunk_size] "
                                                  f"(default {d.chunk_size})")
    p.add_argument("--compression", choices=("zstd", "none"),
                   help=f"[compression] (default {d.compression})")
    p.add_argument("--discover-every", type=float, dest="discover_every_s",
                   help=f"seconds between topic discoveries [discover_every_s] "
                        f"(default {d.discover_every_s})")
    p.add_argument("--drain-timeout", type=float, dest="drain_timeout_s", metavar="S",
                   help=f"after a stop signal, keep recording up to S s while the recorded "
                        f"topics' publishers remain [drain_timeout_s] "
                        f"(default {d.drain_timeout_s})")
    return p


def parse_flags(argv: list[str] | None) -> dict:
    """The flags given (ROS arguments removed first); exits 2 with a message if bad."""
    from rclpy.utilities import remove_ros_args
    flags = explicit_flags(build_parser(),
                           remove_ros_args(sys.argv[1:] if argv is None else argv))
    if "topics" in flags:
        flags["topics"] = tuple(flags["topics"])
    return flags


def parse_args(argv: list[str] | None) -> RecorderConfig:
    """The config of the flags alone (no ROS parameters), checked; exits 2 if bad."""
    cfg = config_from_flags("recorder", RecorderConfig, RULES, parse_flags(argv), check_config)
    return cfg


def check_config(cfg: RecorderConfig) -> None:
    """ValueError for settings that cannot be used."""
    from keepaway_sim import TaskConfig
    TaskConfig.from_name(cfg.task)


def standard_topics(task_name: str) -> dict[str, str]:
    """The topics the simulator and keepers of a task publish -> their types."""
    from keepaway_sim import TaskConfig
    from keepaway_sim.ros import topics as T
    out = {T.EPISODES: "keepaway_msgs/msg/EpisodeSummary", T.CLOCK: "rosgraph_msgs/msg/Clock",
           T.FIELD: "visualization_msgs/msg/MarkerArray"}
    for k in range(TaskConfig.from_name(task_name).n_keepers):
        a = T.agent_name(k)
        out[T.state_topic(a)] = "keepaway_msgs/msg/AgentState"
        out[T.decision_topic(a)] = "keepaway_msgs/msg/Decision"
        out[T.experience_topic(a)] = "keepaway_msgs/msg/Experience"
    return out


def message_class(type_name: str):
    """The Python class of `pkg/msg/Type`."""
    pkg, _, name = type_name.replace("/msg/", "/").partition("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def _policy(value) -> str:
    """An rclpy QoS policy enum as rosbag2 (rmw_qos_*_policy_to_str) spells it."""
    name = getattr(value, "name", str(value)).lower()
    return {"best_effort": "best_effort", "reliable": "reliable", "keep_last": "keep_last",
            "keep_all": "keep_all", "volatile": "volatile", "transient_local": "transient_local",
            "automatic": "automatic", "manual_by_topic": "manual_by_topic",
            "system_default": "system_default", "best_available": "best_available"}.get(
        name, "unknown")


def _duration(value) -> tuple[int, int]:
    """An rclpy Duration as rosbag2's (sec, nsec); rmw's infinite stays infinite."""
    from transfer_tools.bag.qos import INFINITE
    ns = int(getattr(value, "nanoseconds", 0))
    if ns < 0 or ns >= INFINITE[0] * 1_000_000_000 + INFINITE[1]:
        return INFINITE
    return ns // 1_000_000_000, ns % 1_000_000_000


def offered_qos(node, topic: str) -> list:
    """The publishers' QoS of a topic as transfer_tools.bag QosProfiles (all nine fields)."""
    from transfer_tools.bag import QosProfile
    out = []
    for info in node.get_publishers_info_by_topic(topic):
        q = info.qos_profile
        out.append(QosProfile(
            history=_policy(q.history), depth=int(q.depth), reliability=_policy(q.reliability),
            durability=_policy(q.durability), deadline=_duration(q.deadline),
            lifespan=_duration(q.lifespan), liveliness=_policy(q.liveliness),
            liveliness_lease_duration=_duration(q.liveliness_lease_duration),
            avoid_ros_namespace_conventions=bool(q.avoid_ros_namespace_conventions)))
    return out


class RecorderNode:
    """Wires one raw subscription per recorded topic to a BagWriter."""

    def __init__(self, node, params, writer):
        """node: the rclpy node; params: its NodeParams (the config in use: params.config)."""
        self.params = params
        self.cfg = cfg = params.config
        self.writer = writer
        self.node = node
        params.handle("discover_every_s", self.reconfigure)
        self.subs: dict[str, object] = {}
        self.types: dict[str, str] = {}
        self.counts: dict[str, int] = {}
        self.error = ""  # set when the bag could not be written
        expected = standard_topics(cfg.task)
        self.asked = cfg.topics or tuple(expected)  # what must be matched before a run starts
        self.new = [self.subscribe(t, expected[t]) for t in self.asked if t in expected]
        self.ready_sent = False

    def reconfigure(self, cfg: RecorderConfig) -> None:
        self.cfg = cfg
        self.node.get_logger().info(f"looking for new topics every {cfg.discover_every_s} s")

    def selected(self, topic: str) -> bool:
        from keepaway_sim.ros.topics import RECORDER_READY
        if topic == RECORDER_READY:
            return False
        if self.cfg.topics:
            return topic in self.cfg.topics
        return topic == "/clock" or topic.startswith("/keepaway/")

    def unmatched(self) -> list[str]:
        """The asked topics the recorder cannot record yet, with why (empty: ready)."""
        out = []
        for topic in self.asked:
            sub = self.subs.get(topic)
            if sub is None:
                out.append(f"{topic}: not published yet (type unknown)")
            elif sub.get_publisher_count() < 1:
                out.append(f"{topic}: no publisher matched")
        return out

    def publishers_left(self) -> int:
        """Matched publishers of the recorded topics still there."""
        return sum(sub.get_publisher_count() for sub in self.subs.values())

    def subscribe(self, topic: str, type_name: str):
        """A raw subscription whose QoS accepts any publisher of the project's topics."""
        from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

        from keepaway_sim.ros import topics as T
        offered = self.node.get_publishers_info_by_topic(topic)
        # keep_all: a burst the recorder is slow to take waits in the reader's history
        # instead of replacing older messages
        qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=T.DEPTH)
        if offered and any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
                           for i in offered):
            qos.reliability = ReliabilityPolicy.BEST_EFFORT
        self.types[topic] = type_name
        self.counts[topic] = 0
        sub = self.node.create_subscription(
            message_class(type_name), topic, lambda data, info, t=topic: self.on_message(t, data,
                                                                                         info),
            qos, raw=True)
        self.subs[topic] = sub
        return sub

    def on_message(self, topic: str, data: bytes, info) -> None:
        """Raw CDR -> the bag (the topic's channel is added at its first message)."""
        from transfer_tools.bag import BagError
        if self.error:
            return
        try:
            if self.counts[topic] == 0:
                self.writer.add_topic(topic, self.types[topic],
                                      offered_qos(self.node, topic) or None)
            self.writer.write(topic, data, info["received_timestamp"], info["source_timestamp"])
        except BagError as e:  # disk full or another write failure: stop, say what was kept
            self.error = str(e)
            return
        self.counts[topic] += 1

    def discover(self) -> list:
        """Subscribe to selected topics that appeared since the last look."""
        new = []
        for topic, types in self.node.get_topic_names_and_types():
            if topic not in self.subs and self.selected(topic) and types:
                new.append(self.subscribe(topic, types[0]))
        return new


class Readiness:
    """Says once (latched, topics.RECORDER_READY) that every asked topic is matched; logs what
    it still waits for meanwhile."""

    def __init__(self, rec: RecorderNode, node):
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import String

        from keepaway_sim.ros.topics import RECORDER_READY
        self.rec, self.msg = rec, String()
        self.pub = node.create_publisher(String, RECORDER_READY, QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.next_say = time.monotonic() + 2.0

    def check(self) -> bool:
        if self.rec.ready_sent:
            return True
        missing = self.rec.unmatched()
        if missing:
            now = time.monotonic()
            if now >= self.next_say:
                self.rec.node.get_logger().info(f"not ready: {'; '.join(missing)}")
                self.next_say = now + 10.0
            return False
        import json
        self.msg.data = json.dumps({"topics": sorted(self.rec.asked)})
        self.pub.publish(self.msg)
        self.rec.ready_sent = True
        self.rec.node.get_logger().info(f"ready: every one of the {len(self.rec.asked)} "
                                        f"topics asked for is matched")
        return True


def drain(rec: RecorderNode, loop, stop: list) -> None:
    """After a stop signal: keep taking messages while publishers of the recorded topics are
    still there (flushing their last messages), up to drain_timeout_s or a second signal."""
    deadline = time.monotonic() + rec.cfg.drain_timeout_s
    signals = len(stop)
    said = False
    while (not rec.error and len(stop) <= signals and time.monotonic() < deadline
           and rec.publishers_left()):
        if not said:
            rec.node.get_logger().info(
                f"stopping: recording until {rec.publishers_left()} publishers are gone "
                f"(at most {rec.cfg.drain_timeout_s:g} s; signal again to stop now)")
            said = True
        loop.spin_once(0.05)


def default_output() -> str:
    return time.strftime("bags/keepaway_%Y%m%d_%H%M%S", time.gmtime())


def main(argv: list[str] | None = None) -> int:
    """Entry point: record until SIGINT/SIGTERM, then close the bag and list what it holds."""
    flags = parse_node_flags(argv, parse_flags)
    import rclpy

    from keepaway_sim.ros.wait_loop import WaitLoop
    from transfer_tools.bag import BagError, BagWriter, WriterParams

    node, params, _ = start_node("recorder", argv, flags, RecorderConfig, RULES,
                                 lambda _cfg: NODE, check_config,
                                 defaults={"output": default_output()})
    cfg = params.config
    path = Path(cfg.output or default_output())
    if hasattr(signal, "SIGXFSZ"):  # a file-size limit: an error from write(), not a kill
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        writer = BagWriter(path, WriterParams(chunk_size_bytes=cfg.chunk_size,
                                              compression=cfg.compression),
                           with_metadata=True)
    except (OSError, BagError) as e:
        print(f"recorder: error: {e}", file=sys.stderr)
        node.destroy_node()
        rclpy.try_shutdown()
        return 1
    rec = RecorderNode(node, params, writer)
    loop = WaitLoop(rec.node, rec.new)
    ready = Readiness(rec, node)
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    rec.node.get_logger().info(f"recording to {path}")
    last_look = -math.inf
    try:
        while not stop and not rec.error:
            loop.spin_once(0.1)
            if time.monotonic() >= last_look + rec.cfg.discover_every_s:  # may change
                for sub in rec.discover():
                    loop.add_subscription(sub)
                last_look = time.monotonic()
            ready.check()
        drain(rec, loop, stop)
        if not rec.error:
            loop.take_all()
    finally:
        try:
            writer.close()
        except BagError as e:
            rec.error = rec.error or str(e)
        loop.close()
        rec.node.destroy_node()
        rclpy.try_shutdown()
    if rec.error:
        print(f"recorder: error: {rec.error.splitlines()[0]}", file=sys.stderr, flush=True)
        return 1
    total = sum(rec.counts.values())
    print(f"recorder: {path}: {total} messages", flush=True)
    for topic, count in sorted(rec.counts.items()):
        if count:
            print(f"  {topic} [{rec.types[topic]}]: {count}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
