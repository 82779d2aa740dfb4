"""`ros2 run keepaway simulator`: the Keepaway game over ROS 2 (issue 5).

Publishes every keeper's AgentState each cycle on /keepaway/<agent>/state, /clock, an
EpisodeSummary per episode end and the field as a MarkerArray; takes Decisions back. Modes:
lockstep (each cycle waits for the due decisions, with a timeout) and realtime (100 ms per cycle).
"""

from __future__ import annotations

import argparse
import array
import json
import math
import signal
import sys
from dataclasses import dataclass

import numpy as np

from keepaway_sim import KeepawayGame, TaskConfig
from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.params import DEFAULT_PHYSICS, PHYSICS_PRESETS
from keepaway_sim.ros.node_params import Rule, config_from_flags, explicit_flags
from keepaway_sim.ros.node_start import parse_node_flags, start_node


@dataclass(frozen=True)
class SimConfig:
    """Everything the simulator node is run with (printed in its summary)."""

    task: str = "3v2"
    """NvM task name"""
    region_size_m: float = 20.0
    """side of the square region (m)"""
    physics: str = DEFAULT_PHYSICS
    """physics preset: v9 (the paper's era) or server19 (keepaway_sim.params.PHYSICS_PRESETS)"""
    seed: int = 0
    """game seed: same seed, same episodes"""
    mode: str = "lockstep"
    """lockstep or realtime"""
    episodes: int = 0
    """stop after this many episodes (0: no limit)"""
    hours: float = 0.0
    """stop after this many simulated hours (0: no limit)"""
    noise: bool = True
    """simulator noise"""
    decision_timeout_s: float = 1.0
    """lockstep: longest wait for a due decision of a keeper that is not alive (its decision
    writer's DDS liveliness lost: killed, or gone); then HoldBall, counted"""
    silent_timeout_s: float = 60.0
    """lockstep: longest wait for a due decision of a keeper that is alive (e.g. starved of
    CPU) but silent; then HoldBall, counted (0: wait as long as it is alive)"""
    absent_timeout_s: float = 0.0
    """lockstep: wait for a keeper that missed its previous decision and is still not alive
    (0: default it at once; a rejoining keeper is alive again, so it is waited for)"""
    cycle_ms: float = 100.0
    """realtime: wall time per cycle"""
    field_every: int = 10
    """publish the field markers every so many cycles (0: never)"""
    wait_keepers_s: float = 600.0
    """at start, wait up to this long for every keeper and reader to be matched, then exit 1
    without starting (0: wait forever)"""
    min_subscribers: int = 1
    """readers each state topic must have before the run starts (keeper + recorder: 2); the
    other topics need one fewer"""
    wait_recorder: bool = False
    """start only once a recorder said it matched every topic it was asked to record (its
    latched message on /keepaway_recorder/ready); bringup --record sets it"""
    flush_timeout_s: float = 60.0
    """at the end, wait up to this long for every reader (keepers, recorder) to acknowledge
    everything published before exiting; then warn (what is unacknowledged may be lost)"""
    json: bool = False
    """print one JSON line per episode and a JSON summary at the end"""


NODE = "keepaway_simulator"
# Ranges and what may change while the node runs; every other field is read-only.
RULES = {
    "region_size_m": Rule(lo=8.0, hi=1000.0),
    "physics": Rule(choices=tuple(sorted(PHYSICS_PRESETS))),
    "mode": Rule(choices=("lockstep", "realtime")),
    "seed": Rule(lo=0),
    "episodes": Rule(lo=0),
    "hours": Rule(lo=0.0, hi=1e6),
    "decision_timeout_s": Rule(lo=0.0, hi=3600.0, changeable=True),
    "absent_timeout_s": Rule(lo=0.0, hi=3600.0, changeable=True),
    "silent_timeout_s": Rule(lo=0.0, hi=1e6),
    "cycle_ms": Rule(lo=1.0, hi=60_000.0, changeable=True),
    "field_every": Rule(lo=0, hi=1_000_000, changeable=True),
    "wait_keepers_s": Rule(lo=0.0, hi=1e6),
    "min_subscribers": Rule(lo=0, hi=1000),
    "flush_timeout_s": Rule(lo=0.0, hi=1e6),
}


def build_parser() -> argparse.ArgumentParser:
    """The command-line flags: shorthands for the node's ROS parameters of the same names."""
    d = SimConfig()
    p = argparse.ArgumentParser(
        prog="simulator", description=__doc__.splitlines()[0],
        epilog="Every flag sets the ROS parameter named in brackets; --ros-args -p NAME:=VALUE "
               "and --params-file FILE set them too (an explicit flag wins).")
    p.add_argument("--task", help=f"task NvM [task] (default {d.task})")
    p.add_argument("--region-size", type=float, dest="region_size_m",
                   help=f"region side in metres [region_size_m] (default {d.region_size_m})")
    p.add_argument("--physics", choices=sorted(PHYSICS_PRESETS),
                   help=f"physics preset [physics] (default {d.physics})")
    p.add_argument("--seed", type=int, help=f"[seed] (default {d.seed})")
    p.add_argument("--mode", choices=("lockstep", "realtime"), help=f"[mode] (default {d.mode})")
    p.add_argument("--episodes", type=int, help="stop after N episodes [episodes]")
    p.add_argument("--hours", type=float, help="stop after H simulated hours [hours]")
    p.add_argument("--noise", action=argparse.BooleanOptionalAction, help="[noise] (default on)")
    p.add_argument("--decision-timeout", type=float, dest="decision_timeout_s",
                   help=f"lockstep wait per decision, s [decision_timeout_s] "
                        f"(default {d.decision_timeout_s})")
    p.add_argument("--silent-timeout", type=float, dest="silent_timeout_s",
                   help=f"lockstep wait for a live keeper's decision, s, 0: while alive "
                        f"[silent_timeout_s] (default {d.silent_timeout_s})")
    p.add_argument("--absent-timeout", type=float, dest="absent_timeout_s",
                   help=f"lockstep wait for a keeper that missed one, s [absent_timeout_s] "
                        f"(default {d.absent_timeout_s})")
    p.add_argument("--cycle-ms", type=float, help=f"realtime cycle, ms [cycle_ms] "
                                                  f"(default {d.cycle_ms})")
    p.add_argument("--field-every", type=int,
                   help=f"field markers every N cycles, 0: off [field_every] "
                        f"(default {d.field_every})")
    p.add_argument("--wait-keepers", type=float, dest="wait_keepers_s",
                   help=f"wait up to S seconds for the keepers at start [wait_keepers_s] "
                        f"(default {d.wait_keepers_s})")
    p.add_argument("--min-subscribers", type=int,
                   help=f"subscribers per state topic before starting [min_subscribers] "
                        f"(default {d.min_subscribers})")
    p.add_argument("--wait-recorder", action=argparse.BooleanOptionalAction,
                   help="start only once a recorder reports every topic it records matched "
                        "[wait_recorder] (default off)")
    p.add_argument("--flush-timeout", type=float, dest="flush_timeout_s", metavar="S",
                   help=f"at the end, wait up to S s for readers to acknowledge everything "
                        f"[flush_timeout_s] (default {d.flush_timeout_s})")
    p.add_argument("--json", action="store_true",
                   help="JSON lines on stdout [json]")
    return p


def parse_flags(argv: list[str] | None) -> dict:
    """The flags given (ROS arguments removed first); exits 2 with a message if bad."""
    from rclpy.utilities import remove_ros_args
    return explicit_flags(build_parser(), remove_ros_args(sys.argv[1:] if argv is None else argv))


def parse_args(argv: list[str] | None) -> SimConfig:
    """The config of the flags alone (no ROS parameters), checked; exits 2 if bad."""
    cfg = config_from_flags("simulator", SimConfig, RULES, parse_flags(argv), check_config)
    return cfg


def check_config(cfg: SimConfig) -> None:
    """ValueError for settings that cannot be used together."""
    try:
        TaskConfig.from_name(cfg.task, cfg.region_size_m, cfg.physics)
    except ValueError as e:
        raise ValueError(f"task {cfg.task!r}, region_size_m {cfg.region_size_m}: {e}") from None


class SimulatorNode:
    """Wires the simulator's publishers and decision subscriptions around one KeepawayGame."""

    def __init__(self, node, params):
        """node: the rclpy node; params: its NodeParams (the config in use: params.config)."""
        from keepaway_msgs.msg import AgentState, Decision, EpisodeSummary
        from rclpy.event_handler import SubscriptionEventCallbacks
        from rclpy.node import Node
        from rosgraph_msgs.msg import Clock
        from visualization_msgs.msg import MarkerArray

        from keepaway_sim.ros import topics as T
        from keepaway_sim.ros.field_markers import FieldMarkers

        self.params = params
        self.cfg = cfg = params.config
        self.task = TaskConfig.from_name(cfg.task, cfg.region_size_m, cfg.physics)
        self.game = KeepawayGame(self.task, seed=cfg.seed, noise=cfg.noise)
        self.node = node
        for name in ("decision_timeout_s", "absent_timeout_s", "field_every"):
            params.handle(name, self.reconfigure)  # read from self.cfg every cycle
        params.handle("cycle_ms", self.reconfigure, validate=self.check_cycle_ms)
        n = self.task.n_keepers
        self.agents = [T.agent_name(k) for k in range(n)]
        self.state_pubs = [node.create_publisher(AgentState, T.state_topic(a), T.STREAM_QOS)
                           for a in self.agents]
        # alive[k]: live writers of keeper k's decisions (DDS liveliness); None: no event yet
        self.alive: list[int | None] = [None] * n
        self.decision_subs = [
            node.create_subscription(
                Decision, T.decision_topic(a), lambda msg, k=k: self.on_decision(k, msg),
                T.READER_QOS, event_callbacks=SubscriptionEventCallbacks(
                    liveliness=lambda info, k=k: self.on_liveliness(k, info),
                    use_default_callbacks=False))
            for k, a in enumerate(self.agents)]
        self.liveliness_events = [e for sub in self.decision_subs for e in sub.event_handlers]
        self.episode_pub = node.create_publisher(EpisodeSummary, T.EPISODES, T.STREAM_QOS)
        self.clock_pub = node.create_publisher(Clock, T.CLOCK, T.STREAM_QOS)
        self.field_pub = node.create_publisher(MarkerArray, T.FIELD, T.STREAM_QOS)
        self.field = FieldMarkers(n, self.task.n_takers, self.task.region_size_m)
        self.clock = Clock()
        # One reusable message per agent; `views[k]` writes its state vector in place.
        self.states = [AgentState(agent=a, num_keepers=n, num_takers=self.task.n_takers,
                                  region_size_m=self.task.region_size_m,
                                  state=array.array("d", bytes(8 * self.task.n_state_vars)))
                       for a in self.agents]
        self.views = [np.frombuffer(m.state, dtype=np.float64) for m in self.states]
        self.summary_msg = EpisodeSummary(num_keepers=n, num_takers=self.task.n_takers,
                                          region_size_m=self.task.region_size_m)
        # Decisions due this cycle: keeper -> action, filled by on_decision.
        self.due: set[int] = set()
        self.actions: dict[int, int] = {}
        self.received = [0] * n
        self.stale = 0
        # the recorder's latched "every topic I record is matched" (None: not heard yet)
        self.recorder_ready: str | None = None
        self.ready_subs = []
        if cfg.wait_recorder:
            from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
            from std_msgs.msg import String

            self.ready_subs = [node.create_subscription(
                String, T.RECORDER_READY, self.on_recorder_ready, QoSProfile(
                    depth=1, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.TRANSIENT_LOCAL))]

    def reconfigure(self, cfg: SimConfig) -> None:
        """A changed parameter: the loop reads self.cfg every cycle."""
        self.cfg = cfg
        self.node.get_logger().info(f"parameters now: cycle_ms {cfg.cycle_ms}, "
                                    f"decision_timeout_s {cfg.decision_timeout_s}, "
                                    f"absent_timeout_s {cfg.absent_timeout_s}, "
                                    f"field_every {cfg.field_every}")

    def check_cycle_ms(self, cfg: SimConfig) -> None:
        if cfg.mode != "realtime":
            raise ValueError("cycle_ms paces realtime mode only; this simulator runs "
                             f"{cfg.mode} (mode is read-only)")

    def on_decision(self, k: int, msg) -> None:
        """Accept a due keeper's decision for the current cycle; count anything else as stale."""
        g = self.game
        if k in self.due and msg.episode == g.episode and msg.cycle == g.cycle:
            if 0 <= msg.action < self.task.n_actions:
                self.actions[k] = int(msg.action)
                self.due.discard(k)
                self.received[k] += 1
                return
            self.node.get_logger().warning(
                f"{self.agents[k]}: action {msg.action} is not in 0..{self.task.n_actions - 1};"
                " HoldBall instead", throttle_duration_sec=5.0)
        self.stale += 1

    def on_recorder_ready(self, msg) -> None:
        if self.recorder_ready is None:
            self.node.get_logger().info(f"the recorder is ready: {msg.data}")
        self.recorder_ready = msg.data

    def on_liveliness(self, k: int, info) -> None:
        self.alive[k] = int(info.alive_count)

    def is_alive(self, k: int) -> bool:
        """Keeper k's process is there: its decision writer is alive (before the first
        liveliness event: it has a matched writer)."""
        alive = self.alive[k]
        if alive is None:
            return self.decision_subs[k].get_publisher_count() > 0
        return alive > 0

    def missing(self) -> list[str]:
        """What keepers_connected still waits for, one entry per topic."""
        n = self.cfg.min_subscribers
        out = [f"{p.topic_name}: {p.get_subscription_count()} of {n} readers"
               for p in self.state_pubs if p.get_subscription_count() < n]
        out += [f"{p.topic_name}: {p.get_subscription_count()} of {n - 1} readers"
                for p in (self.clock_pub, self.episode_pub, self.field_pub)
                if p.get_subscription_count() < n - 1]
        out += [f"{s.topic_name}: no keeper" for s in self.decision_subs
                if s.get_publisher_count() < 1]
        if self.cfg.wait_recorder and self.recorder_ready is None:
            out.append("the recorder: not ready (it has not matched every topic it records; "
                       "its log says which)")
        return out

    def keepers_connected(self) -> bool:
        """Every state topic has its subscribers and every decision topic a publisher."""
        n = self.cfg.min_subscribers  # per state topic: its keeper + (n - 1) others (recorder)
        return (all(p.get_subscription_count() >= n for p in self.state_pubs)
                and all(p.get_subscription_count() >= n - 1
                        for p in (self.clock_pub, self.episode_pub, self.field_pub))
                and all(s.get_publisher_count() >= 1 for s in self.decision_subs)
                and (not self.cfg.wait_recorder or self.recorder_ready is not None))


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, run the game until its stop condition or a signal, print a summary."""
    flags = parse_node_flags(argv, parse_flags)
    import rclpy

    from keepaway_sim.ros.sim_loop import NotConnected, SimLoop

    node, params, _ = start_node("simulator", argv, flags, SimConfig, RULES, lambda _cfg: NODE,
                                 check_config)
    cfg = params.config
    sim = SimulatorNode(node, params)
    loop = SimLoop(sim)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, loop.request_stop)
    try:
        summary = loop.run()
    except NotConnected as e:
        sim.node.get_logger().error(str(e))
        print(f"simulator: error: {e}", file=sys.stderr, flush=True)
        return 1
    finally:
        loop.close()
        sim.node.destroy_node()
        rclpy.try_shutdown()
    if cfg.json:
        print(json.dumps({"event": "end", **summary}), flush=True)
    else:
        print(f"simulator: {summary['episodes']} episodes, {summary['total_cycles']} cycles, "
              f"{summary['cycles_per_s']:.0f} cycles/s, mean hold "
              f"{summary['mean_hold_s']:.2f} s, defaulted {summary['defaulted']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
