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
from dataclasses import asdict, dataclass

import numpy as np

from keepaway_sim import KeepawayGame, TaskConfig

CYCLES_PER_HOUR = 36_000


@dataclass(frozen=True)
class SimConfig:
    """Everything the simulator node is run with (printed in its summary)."""

    task: str = "3v2"
    """NvM task name"""
    region_size_m: float = 20.0
    """side of the square region (m)"""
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
    absent_timeout_s: float = 0.05
    """lockstep: wait for a keeper that missed its previous decision (rejoin detection)"""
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
    json: bool = False
    """print one JSON line per episode and a JSON summary at the end"""


def parse_args(argv: list[str] | None) -> SimConfig:
    """Parse the command line (ROS arguments removed first); exits 2 with a message if bad."""
    d = SimConfig()
    p = argparse.ArgumentParser(prog="simulator", description=__doc__.splitlines()[0])
    p.add_argument("--task", default=d.task, help="task NvM (default %(default)s)")
    p.add_argument("--region-size", type=float, default=d.region_size_m, dest="region_size_m",
                   help="region side in metres (default %(default)s)")
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--mode", choices=("lockstep", "realtime"), default=d.mode)
    p.add_argument("--episodes", type=int, default=d.episodes, help="stop after N episodes")
    p.add_argument("--hours", type=float, default=d.hours, help="stop after H simulated hours")
    p.add_argument("--noise", action=argparse.BooleanOptionalAction, default=d.noise)
    p.add_argument("--decision-timeout", type=float, default=d.decision_timeout_s,
                   dest="decision_timeout_s", help="lockstep wait per decision, s")
    p.add_argument("--silent-timeout", type=float, default=d.silent_timeout_s,
                   dest="silent_timeout_s",
                   help="lockstep wait for a live keeper's decision, s (0: while alive)")
    p.add_argument("--absent-timeout", type=float, default=d.absent_timeout_s,
                   dest="absent_timeout_s", help="lockstep wait for a keeper that missed one, s")
    p.add_argument("--cycle-ms", type=float, default=d.cycle_ms, help="realtime cycle, ms")
    p.add_argument("--field-every", type=int, default=d.field_every,
                   help="field markers every N cycles (0: off)")
    p.add_argument("--wait-keepers", type=float, default=d.wait_keepers_s, dest="wait_keepers_s",
                   help="wait up to S seconds for the keepers at start")
    p.add_argument("--min-subscribers", type=int, default=d.min_subscribers,
                   help="subscribers per state topic before starting (default %(default)s)")
    p.add_argument("--json", action="store_true", help="JSON lines on stdout")
    from rclpy.utilities import remove_ros_args
    args = p.parse_args(remove_ros_args(sys.argv[1:] if argv is None else argv))
    cfg = SimConfig(**vars(args))
    try:
        TaskConfig.from_name(cfg.task, cfg.region_size_m)
    except ValueError as e:
        p.error(str(e))
    for name in ("episodes", "hours", "decision_timeout_s", "absent_timeout_s", "field_every",
                 "wait_keepers_s", "min_subscribers", "silent_timeout_s"):
        if getattr(cfg, name) < 0:
            p.error(f"{name} must be >= 0, got {getattr(cfg, name)}")
    for name in ("hours", "decision_timeout_s", "absent_timeout_s", "wait_keepers_s",
                 "silent_timeout_s", "cycle_ms"):
        if not math.isfinite(getattr(cfg, name)):
            p.error(f"{name} must be finite, got {getattr(cfg, name)}")
    if cfg.cycle_ms <= 0:
        p.error(f"cycle-ms must be > 0, got {cfg.cycle_ms}")
    return cfg


class SimulatorNode:
    """Wires the simulator's publishers and decision subscriptions around one KeepawayGame."""

    def __init__(self, cfg: SimConfig):
        from keepaway_msgs.msg import AgentState, Decision, EpisodeSummary
        from rclpy.event_handler import SubscriptionEventCallbacks
        from rclpy.node import Node
        from rosgraph_msgs.msg import Clock
        from visualization_msgs.msg import MarkerArray

        from keepaway_sim.ros import topics as T
        from keepaway_sim.ros.field_markers import FieldMarkers

        self.cfg = cfg
        self.task = TaskConfig.from_name(cfg.task, cfg.region_size_m)
        self.game = KeepawayGame(self.task, seed=cfg.seed, noise=cfg.noise)
        self.node = node = Node("keepaway_simulator")
        for name, value in asdict(cfg).items():
            node.declare_parameter(name, value)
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
        return out

    def keepers_connected(self) -> bool:
        """Every state topic has its subscribers and every decision topic a publisher."""
        n = self.cfg.min_subscribers  # per state topic: its keeper + (n - 1) others (recorder)
        return (all(p.get_subscription_count() >= n for p in self.state_pubs)
                and all(p.get_subscription_count() >= n - 1
                        for p in (self.clock_pub, self.episode_pub, self.field_pub))
                and all(s.get_publisher_count() >= 1 for s in self.decision_subs))


def main(argv: list[str] | None = None) -> int:
    """Entry point: parse, run the game until its stop condition or a signal, print a summary."""
    cfg = parse_args(argv)
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from keepaway_sim.ros.sim_loop import NotConnected, SimLoop

    from keepaway_sim.ros.topics import use_fast_dds_profile

    use_fast_dds_profile()
    rclpy.init(args=sys.argv if argv is None else ["simulator", *argv],
               signal_handler_options=SignalHandlerOptions.NO)
    sim = SimulatorNode(cfg)
    loop = SimLoop(sim)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, loop.request_stop)
    from keepaway_sim.ros.processes import end_with_ros2_parent
    end_with_ros2_parent()  # real `ros2 run`/`ros2 launch` forward no SIGTERM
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
