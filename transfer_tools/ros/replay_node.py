"""`ros2 run keepaway replay BAG`: publish a recorded MCAP bag back onto its topics (issue 8).

The recorded CDR bytes go out on their original topics with their original types, in bag order,
at the recorded simulated pace (x --rate, or --fast), /clock included, so use_sim_time nodes
follow. Pause/resume: service /keepaway_replay/pause (std_srvs/SetBool, data=true pauses).
After each pass, once every subscriber acknowledged it, an end marker goes out on
/keepaway_replay/end (std_msgs/String, JSON {"pass", "messages", "topics": {topic: count}}).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from dataclasses import dataclass

from keepaway_sim.ros.node_params import Rule, explicit_flags
from keepaway_sim.ros.node_start import parse_node_flags, start_node

NODE = "keepaway_replay"
END_TOPIC = f"/{NODE}/end"
PAUSE_SERVICE = f"/{NODE}/pause"
ACK_EVERY = 200  # messages between waits for every subscriber's acknowledgement
MIN_DEPTH = 1000  # publisher history: more than ACK_EVERY, so a lagging reader loses nothing
ACK_TIMEOUT_S = 30.0
DISCOVERY_GRACE_S = 1.0  # after the publishers see their subscribers, for the reverse direction


@dataclass(frozen=True)
class ReplayConfig:
    """What the replay is run with."""

    bag: str = ""
    """the bag to replay (bag directory or .mcap; required)"""
    topics: tuple[str, ...] = ()
    """only these topics (/clock among them to keep simulated time); () = all"""
    rate: float = 1.0
    """times the recorded (simulated) pace"""
    fast: bool = False
    """as fast as the subscribers take it"""
    start_s: float | None = None
    """first simulated time, s"""
    end_s: float | None = None
    """last simulated time, s"""
    episodes: tuple[int, int] | None = None
    """first and last episode (inclusive)"""
    loop: bool = False
    """start again at the end, until interrupted"""
    wait_subscribers: int = 0
    """wait until every replayed topic has this many subscribers"""
    wait_timeout_s: float = 30.0
    """give up waiting for subscribers after this long (then replay anyway)"""
    progress_every_s: float = 2.0
    """seconds between progress lines (0: none)"""


def strip_ros_args(argv: list[str]) -> list[str]:
    """Drop `--ros-args ... [--]` (rclpy's own arguments) without importing rclpy."""
    if "--ros-args" not in argv:
        return list(argv)
    i = argv.index("--ros-args")
    end = argv.index("--", i) + 1 if "--" in argv[i:] else len(argv)
    return argv[:i] + argv[end:]


# Ranges and what may change while replaying; every other field is read-only.
RULES = {
    "rate": Rule(lo=1e-6, hi=1e6, changeable=True),
    "fast": Rule(changeable=True, note="true: rate is ignored"),
    "start_s": Rule(lo=0.0, hi=1e12, none=0.0, note="0: from the start"),
    "end_s": Rule(lo=0.0, hi=1e12, none=0.0, note="0: to the end"),
    "loop": Rule(changeable=True),
    "wait_subscribers": Rule(lo=0, hi=1000),
    "wait_timeout_s": Rule(lo=0.0, hi=1e6),
    "progress_every_s": Rule(lo=0.0, hi=1e6, changeable=True),
}


def build_parser() -> argparse.ArgumentParser:
    """The command-line flags: shorthands for the node's ROS parameters of the same names."""
    from transfer_tools.cli.common import episode_range
    p = argparse.ArgumentParser(
        prog="replay", description=__doc__.splitlines()[0],
        epilog="Every flag sets the ROS parameter named in brackets; --ros-args -p NAME:=VALUE "
               "and --params-file FILE set them too (an explicit flag wins).")
    p.add_argument("bag", nargs="?", help="bag directory or .mcap file [bag]")
    p.add_argument("--topics", nargs="+", metavar="TOPIC",
                   help="only these topics (default: all, /clock included) [topics]")
    pace = p.add_mutually_exclusive_group()
    pace.add_argument("--rate", type=float, help="times the recorded pace [rate] (default 1)")
    pace.add_argument("--fast", action="store_true", help="as fast as possible [fast]")
    p.add_argument("--start", type=float, dest="start_s", metavar="S",
                   help="first simulated time, s [start_s]")
    p.add_argument("--end", type=float, dest="end_s", metavar="S",
                   help="last simulated time, s [end_s]")
    p.add_argument("--episodes", type=episode_range, metavar="A:B",
                   help="episode range FIRST:LAST (inclusive) [episodes]")
    p.add_argument("--loop", action="store_true", help="replay again and again [loop]")
    p.add_argument("--wait-subscribers", type=int, metavar="N",
                   help="wait until each replayed topic has N subscribers [wait_subscribers]")
    p.add_argument("--wait-timeout", type=float, dest="wait_timeout_s", metavar="S",
                   help="seconds to wait for them [wait_timeout_s] (default 30)")
    p.add_argument("--progress-every", type=float, dest="progress_every_s", metavar="S",
                   help="seconds between progress lines, 0: none [progress_every_s] (default 2)")
    return p


def parse_flags(argv: list[str] | None) -> dict:
    """The flags given (no ROS needed, so --help works anywhere); exits 2 if bad."""
    p = build_parser()
    flags = explicit_flags(p, strip_ros_args(sys.argv[1:] if argv is None else argv))
    if flags.get("bag") is None:
        flags.pop("bag", None)
    if "rate" in flags and not flags["rate"] > 0:
        p.error(f"--rate must be > 0, got {flags['rate']}")
    for name, flag in (("wait_subscribers", "--wait-subscribers"),
                       ("wait_timeout_s", "--wait-timeout"),
                       ("progress_every_s", "--progress-every")):
        if flags.get(name, 0) < 0:
            p.error(f"{flag} must be >= 0, got {flags[name]}")
    if "topics" in flags:
        flags["topics"] = tuple(flags["topics"])
    return flags


def parse_args(argv: list[str] | None) -> ReplayConfig:
    """The config of the flags alone (no ROS parameters); exits 2 if bad."""
    return ReplayConfig(**parse_flags(argv))


def check_config(cfg: ReplayConfig) -> None:
    """ValueError for settings that cannot be used."""
    if not cfg.bag:
        raise ValueError("no bag to replay: give BAG (or the parameter bag)")
    if cfg.start_s is not None and cfg.end_s is not None and cfg.start_s > cfg.end_s:
        raise ValueError(f"empty simulated time range {cfg.start_s}..{cfg.end_s}")


def open_plan(cfg: ReplayConfig, warn):
    """Check the bag and the options; skip (and `warn` about) types that are not installed."""
    from transfer_tools.bag import BagReader
    from transfer_tools.replay.schedule import ReplayOptions, plan_replay
    from transfer_tools.ros.recorder_node import message_class

    reader = BagReader(cfg.bag)
    info = reader.topics
    skip = []
    for topic in cfg.topics or sorted(info):
        if topic not in info:
            continue  # plan_replay names it
        try:
            message_class(info[topic].type_name)
        except (ImportError, AttributeError, ValueError):
            warn(f"skipping {topic}: message type {info[topic].type_name} is not installed")
            skip.append(topic)
    first, last = cfg.episodes or (None, None)
    return plan_replay(reader, ReplayOptions(cfg.topics, tuple(skip), cfg.start_s, cfg.end_s,
                                             first, last))


def publisher_qos(metadata: dict[str, str]):
    """The recorded publisher's reliability and durability, with a history deep enough."""
    import yaml
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    try:
        offered = yaml.safe_load(metadata.get("offered_qos_profiles") or "[]") or []
        first = offered[0] if isinstance(offered, list) and offered else {}
    except yaml.YAMLError:
        first = {}
    best_effort = str(first.get("reliability", "")).lower() in ("best_effort", "2")
    latched = str(first.get("durability", "")).lower() in ("transient_local", "1")
    depth = max(int(first.get("depth", 0) or 0), MIN_DEPTH)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.BEST_EFFORT if best_effort
                      else ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


class ReplayNode:
    """Wires one raw publisher per replayed topic, the end marker and the pause service."""

    def __init__(self, plan, node, params):
        """node: the rclpy node; params: its NodeParams (the config in use: params.config)."""
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from std_msgs.msg import String
        from std_srvs.srv import SetBool

        from transfer_tools.replay.schedule import Pacer
        from transfer_tools.ros.recorder_node import message_class

        self.plan, self.cfg = plan, params.config
        self.node = node
        params.handle("rate", self.reconfigure)
        params.handle("fast", self.reconfigure)
        params.handle("loop", self.reconfigure)
        params.handle("progress_every_s", self.reconfigure)
        info = plan.reader.topics
        self.pubs = {t: node.create_publisher(message_class(ty), t,
                                              publisher_qos(info[t].metadata))
                     for t, ty in plan.topics.items()}
        self.end_pub = node.create_publisher(
            String, END_TOPIC, QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.end_msg = String()
        self.pause_srv = node.create_service(SetBool, PAUSE_SERVICE, self.on_pause)
        self.pacer = Pacer(None if self.cfg.fast else self.cfg.rate)
        self.sim_ns = 0

    def reconfigure(self, cfg: ReplayConfig) -> None:
        """A changed pace takes effect from the next message on; loop at the end of a pass."""
        self.cfg = cfg
        rate = None if cfg.fast else cfg.rate
        if rate != self.pacer.rate:
            self.pacer.rate = rate
            self.pacer.restart()  # the next message anchors the new pace
        pace = "as fast as possible" if rate is None else f"at {rate:g}x the recorded pace"
        self.node.get_logger().info(f"now {pace}{', looping' if cfg.loop else ''}")

    def on_pause(self, request, response):
        """SetBool: data=true pauses, false resumes; saying where the replay is."""
        now = time.monotonic()
        changed = self.pacer.pause(now) if request.data else self.pacer.resume(now)
        state = "paused" if self.pacer.paused else "playing"
        response.success = True
        response.message = (f"{state} at simulated time {self.sim_ns / 1e9:.1f} s"
                            + ("" if changed else f" (already {state})"))
        self.node.get_logger().info(response.message)
        return response

    def publish(self, item) -> None:
        """The recorded bytes, unchanged, on the recorded topic."""
        self.sim_ns = item.sim_ns
        self.pubs[item.topic].publish(item.data)

    def wait_acked(self, topics) -> bool:
        """Block until every subscriber acknowledged what these topics published."""
        return all(self.pubs[t].wait_for_all_acked(rclpy_seconds(ACK_TIMEOUT_S)) for t in topics)

    def publish_end(self, passes: int, counts: dict[str, int]) -> None:
        self.end_msg.data = json.dumps({"pass": passes, "messages": sum(counts.values()),
                                        "topics": counts})
        self.end_pub.publish(self.end_msg)


class Replay:
    """The replay loop: pace, publish, keep subscribers in step, report progress."""

    def __init__(self, rn: ReplayNode, loop, say):
        from transfer_tools.replay.schedule import ReplayProgress
        self.rn, self.loop, self.say = rn, loop, say
        self.progress = ReplayProgress()
        self.stop = False
        self.next_line = time.monotonic() + rn.cfg.progress_every_s

    def request_stop(self, *_args) -> None:
        self.stop = True

    def wait_for_subscribers(self, n: int, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        pubs = self.rn.pubs
        while not self.stop and time.monotonic() < deadline and any(
                p.get_subscription_count() < n for p in pubs.values()):
            self.loop.spin_once(0.05)
        short = sorted(t for t, p in pubs.items() if p.get_subscription_count() < n)
        if short:
            self.say(f"warning: fewer than {n} subscribers on {', '.join(short)}; replaying")
        grace = time.monotonic() + DISCOVERY_GRACE_S
        while time.monotonic() < grace and not self.stop:
            self.loop.spin_once(0.05)

    def wait_until_due(self, item) -> None:
        pacer = self.rn.pacer
        while not self.stop:
            wait = pacer.wait_s(item.sim_ns, time.monotonic())
            if wait <= 0:
                return
            self.loop.spin_once(min(wait, 0.1))

    def run_pass(self) -> dict[str, int]:
        """One pass over the schedule; topic -> messages published."""
        from transfer_tools.replay.schedule import schedule
        rn, progress, cfg = self.rn, self.progress, self.rn.cfg
        rn.pacer.restart()
        counts: dict[str, int] = {}
        unacked: set[str] = set()
        for item in schedule(rn.plan):
            self.wait_until_due(item)
            if self.stop:
                break
            rn.publish(item)
            progress.add(item)
            counts[item.topic] = counts.get(item.topic, 0) + 1
            unacked.add(item.topic)
            if progress.messages % ACK_EVERY == 0:
                self.sync(unacked)
                self.loop.spin_once(0.0)  # serve pause requests in --fast too
            if cfg.progress_every_s and time.monotonic() >= self.next_line:
                self.say(progress.line())
                self.next_line = time.monotonic() + cfg.progress_every_s
        self.sync(unacked)
        return counts

    def sync(self, topics: set[str]) -> None:
        if topics and not self.rn.wait_acked(sorted(topics)):
            self.say(f"warning: a subscriber of {', '.join(sorted(topics))} did not acknowledge "
                     f"within {ACK_TIMEOUT_S:.0f} s")
        topics.clear()

    def run(self) -> float:
        """Every pass (one, or until stopped with --loop); the wall time spent playing."""
        t0 = time.monotonic()
        while not self.stop:
            counts = self.run_pass()
            if self.stop:
                break
            self.progress.passes += 1
            self.rn.publish_end(self.progress.passes, counts)
            if not self.rn.cfg.loop:
                break
        wall = time.monotonic() - t0
        self.rn.end_pub.wait_for_all_acked(rclpy_seconds(5.0))
        return wall


def rclpy_seconds(seconds: float):
    from rclpy.duration import Duration
    return Duration(nanoseconds=int(seconds * 1e9))


def main(argv: list[str] | None = None) -> int:
    """Entry point: replay the bag; 0 at its end, 1 for a bad bag, 130 if interrupted."""
    flags = parse_node_flags(argv, parse_flags)

    def say(text: str) -> None:
        print(f"replay: {text}", file=sys.stderr if text.startswith(("warning", "error"))
              else sys.stdout, flush=True)

    def plan_of(cfg: ReplayConfig):
        from transfer_tools.bag import BagError
        try:
            plan = open_plan(cfg, lambda text: say(f"warning: {text}"))
        except (BagError, OSError) as e:
            say(f"error: {str(e).splitlines()[0]}")
            return None
        if not plan.topics:
            say(f"error: {cfg.bag}: nothing to replay (no topic of an installed type selected)")
            return None
        return plan

    argv_all = sys.argv[1:] if argv is None else list(argv)
    plan = None
    if "bag" in flags and "--ros-args" not in argv_all:  # bad bags fail before any ROS
        plan = plan_of(ReplayConfig(**flags))
        if plan is None:
            return 1
    import rclpy

    from keepaway_sim.ros.wait_loop import WaitLoop
    from transfer_tools.bag import BagError

    node, params, _ = start_node("replay", argv, flags, ReplayConfig, RULES, lambda _cfg: NODE,
                                 check_config)
    cfg = params.config
    if plan is None or cfg != ReplayConfig(**flags):  # parameters chose what to replay
        plan = plan_of(cfg)
        if plan is None:
            node.destroy_node()
            rclpy.try_shutdown()
            return 1
    rn = ReplayNode(plan, node, params)
    loop = WaitLoop(rn.node)
    replay = Replay(rn, loop, say)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, replay.request_stop)
    pace = "as fast as possible" if cfg.fast else f"at {cfg.rate:g}x the recorded pace"
    say(f"{plan.reader.path}: {plan.total} messages on {len(plan.topics)} topics, {pace}"
        + (", looping" if cfg.loop else ""))
    try:
        if cfg.wait_subscribers:
            replay.wait_for_subscribers(cfg.wait_subscribers, cfg.wait_timeout_s)
        wall = replay.run()
    except BagError as e:  # damage found while playing (a chunk that fails its check)
        say(f"error: {str(e).splitlines()[0]}")
        return 1
    finally:
        loop.close()
        rn.node.destroy_node()
        rclpy.try_shutdown()
    p = replay.progress
    say(f"{'interrupted' if replay.stop else 'done'}: {p.line()}; {p.passes} complete "
        f"pass(es) in {wall:.2f} s wall time")
    return 130 if replay.stop else 0


if __name__ == "__main__":
    sys.exit(main())
