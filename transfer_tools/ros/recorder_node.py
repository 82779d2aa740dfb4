"""`ros2 run keepaway recorder`: record topics to an MCAP bag in the rosbag2 conventions (issue 5).

Raw subscriptions (the CDR bytes as they came off the wire) written by transfer_tools.bag's
BagWriter, with the publishers' offered QoS as channel metadata. Default: every /keepaway topic
and /clock (the task's standard topics subscribed at once, others as they are discovered).
SIGINT/SIGTERM: take what is still queued, close the file. After SIGKILL: `recover` the bag.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path

@dataclass(frozen=True)
class RecorderConfig:
    """What the recorder is run with."""

    output: str = ""
    """bag file (.mcap); "" = bags/keepaway_<UTC time>.mcap"""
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


def parse_args(argv: list[str] | None) -> RecorderConfig:
    """Parse the command line (ROS arguments removed first); exits 2 with a message if bad."""
    d = RecorderConfig()
    p = argparse.ArgumentParser(prog="recorder", description=__doc__.splitlines()[0])
    p.add_argument("--output", "-o", default=d.output, help="bag path (.mcap)")
    p.add_argument("--topics", nargs="*", default=list(d.topics),
                   help="topics to record (default: /keepaway/* and /clock)")
    p.add_argument("--task", default=d.task, help="task whose standard topics to expect")
    p.add_argument("--chunk-size", type=int, default=d.chunk_size, help="bytes per chunk")
    p.add_argument("--compression", choices=("zstd", "none"), default=d.compression)
    p.add_argument("--discover-every", type=float, default=d.discover_every_s,
                   dest="discover_every_s", help="seconds between topic discoveries")
    from rclpy.utilities import remove_ros_args
    args = p.parse_args(remove_ros_args(sys.argv[1:] if argv is None else argv))
    cfg = RecorderConfig(**{**vars(args), "topics": tuple(args.topics)})
    from keepaway_sim import TaskConfig
    try:
        TaskConfig.from_name(cfg.task)
    except ValueError as e:
        p.error(str(e))
    if cfg.chunk_size <= 0 or cfg.discover_every_s <= 0:
        p.error("chunk-size and discover-every must be > 0")
    return cfg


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


def offered_qos(node, topic: str) -> list:
    """The publishers' QoS of a topic as transfer_tools.bag QosProfiles."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy
    from transfer_tools.bag import QosProfile
    out = []
    for info in node.get_publishers_info_by_topic(topic):
        q = info.qos_profile
        out.append(QosProfile(
            history="keep_all" if q.history == HistoryPolicy.KEEP_ALL else "keep_last",
            depth=int(q.depth),
            reliability="best_effort" if q.reliability == ReliabilityPolicy.BEST_EFFORT
            else "reliable",
            durability="transient_local" if q.durability == DurabilityPolicy.TRANSIENT_LOCAL
            else "volatile"))
    return out


class RecorderNode:
    """Wires one raw subscription per recorded topic to a BagWriter."""

    def __init__(self, cfg: RecorderConfig, writer):
        from rclpy.node import Node
        self.cfg = cfg
        self.writer = writer
        self.node = Node("keepaway_recorder")
        self.subs: dict[str, object] = {}
        self.types: dict[str, str] = {}
        self.counts: dict[str, int] = {}
        expected = standard_topics(cfg.task)
        wanted = cfg.topics or tuple(expected)
        self.new = [self.subscribe(t, expected[t]) for t in wanted if t in expected]

    def selected(self, topic: str) -> bool:
        if self.cfg.topics:
            return topic in self.cfg.topics
        return topic == "/clock" or topic.startswith("/keepaway/")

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
        if self.counts[topic] == 0:
            self.writer.add_topic(topic, self.types[topic], offered_qos(self.node, topic) or None)
        self.counts[topic] += 1
        self.writer.write(topic, data, info["received_timestamp"], info["source_timestamp"])

    def discover(self) -> list:
        """Subscribe to selected topics that appeared since the last look."""
        new = []
        for topic, types in self.node.get_topic_names_and_types():
            if topic not in self.subs and self.selected(topic) and types:
                new.append(self.subscribe(topic, types[0]))
        return new


def default_output() -> str:
    return time.strftime("bags/keepaway_%Y%m%d_%H%M%S.mcap", time.gmtime())


def main(argv: list[str] | None = None) -> int:
    """Entry point: record until SIGINT/SIGTERM, then close the bag and list what it holds."""
    cfg = parse_args(argv)
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from keepaway_sim.ros.wait_loop import WaitLoop
    from transfer_tools.bag import BagError, BagWriter, WriterParams

    path = Path(cfg.output or default_output())
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        writer = BagWriter(path, WriterParams(chunk_size_bytes=cfg.chunk_size,
                                              compression=cfg.compression))
    except (OSError, BagError) as e:
        print(f"recorder: error: {e}", file=sys.stderr)
        return 1
    from keepaway_sim.ros.topics import use_fast_dds_profile

    use_fast_dds_profile()
    rclpy.init(args=sys.argv if argv is None else ["recorder", *argv],
               signal_handler_options=SignalHandlerOptions.NO)
    rec = RecorderNode(cfg, writer)
    loop = WaitLoop(rec.node, rec.new)
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    from keepaway_sim.ros.processes import end_with_ros2_parent
    end_with_ros2_parent()  # real `ros2 run`/`ros2 launch` forward no SIGTERM
    rec.node.get_logger().info(f"recording to {path}")
    next_look = 0.0
    try:
        while not stop:
            loop.spin_once(0.1)
            if time.monotonic() >= next_look:
                for sub in rec.discover():
                    loop.add_subscription(sub)
                next_look = time.monotonic() + cfg.discover_every_s
        loop.take_all()
    finally:
        writer.close()
        loop.close()
        rec.node.destroy_node()
        rclpy.try_shutdown()
    total = sum(rec.counts.values())
    print(f"recorder: {path}: {total} messages", flush=True)
    for topic, count in sorted(rec.counts.items()):
        if count:
            print(f"  {topic} [{rec.types[topic]}]: {count}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
