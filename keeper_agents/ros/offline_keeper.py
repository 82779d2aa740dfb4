"""Offline-mode keeper: learns a representation from replayed experience, not by acting (issue 8).

Subscribes to /keepaway/<agent>/experience (keepaway_msgs/Experience), keeps the tuples in
arrival order and, when the replay ends, trains the target with the transfer method the
`transfer` CLI runs (same tuples, same seed -> same checkpoint), writes the checkpoint, exits 0.
The end: the replay's end marker (/keepaway_replay/end, once every tuple it counts arrived), the
service /keepaway/<agent>/train_offline (std_srvs/Trigger), or --idle-timeout seconds without a
tuple. Pipeline: `offline_keeper --agent keeper_0 ... & replay BAG --topics
/keepaway/keeper_0/experience --wait-subscribers 1`. One agent's tuples arrive in bag order; with
several agents, tuples of different topics keep their arrival order, which can differ from the
bag's, and order-dependent methods may then differ from `transfer` in the last digits.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from keepaway_sim.ros.node_params import (
    STRS, ConfigError, Rule, declare_config, explicit_flags, fail,
)
from transfer_tools.offline_run import TransferSpec
from transfer_tools.ros.replay_node import END_TOPIC, strip_ros_args


@dataclass(frozen=True)
class OfflineConfig(TransferSpec):
    """What the offline keeper is run with: the `transfer` CLI's spec, its filters, the ending."""

    agents: tuple[str, ...] = ("keeper_0",)
    """agents whose experience topics are subscribed"""
    episodes: tuple[int, int] | None = None
    """only tuples of these episodes (inclusive)"""
    last: int | None = None
    """only the last N tuples"""
    out: str = ""
    """checkpoint to write; "" = checkpoints/<agent>_<method>.npz"""
    idle_timeout_s: float = 0.0
    """train after this many seconds without a tuple (0: only marker or service)"""
    end_grace_s: float = 10.0
    """after the end marker, wait this long for tuples it counts that did not arrive yet"""


# Ranges and what may change while collecting; every other field is read-only.
RULES = {
    "region_size_m": Rule(lo=0.0, hi=1000.0),
    "seed": Rule(lo=0),
    "last": Rule(lo=0, none=0, note="0: all"),
    "idle_timeout_s": Rule(lo=0.0, hi=1e6, changeable=True),
    "end_grace_s": Rule(lo=0.0, hi=1e6, changeable=True),
}
KINDS = {"agents": STRS}  # never empty, so a string array (ROS has no typed empty array)


def build_parser() -> argparse.ArgumentParser:
    """The command-line flags: shorthands for the node's ROS parameters of the same names."""
    from transfer_tools.cli.common import episode_range, json_dict
    d = OfflineConfig()
    p = argparse.ArgumentParser(
        prog="offline_keeper", description=__doc__.splitlines()[0],
        epilog="Every flag sets the ROS parameter named in brackets; --ros-args -p NAME:=VALUE "
               "and --params-file FILE set them too (an explicit flag wins).")
    p.add_argument("--agent", action="append", dest="agents", help="keeper_<k>, repeatable "
                   "(default keeper_0) [agents]")
    p.add_argument("--method", help=f"transfer method [method] (default {d.method})")
    p.add_argument("--target", help=f"target representation [target] (default {d.target})")
    p.add_argument("--target-params", type=json_dict, help="JSON object [target_params]")
    p.add_argument("--target-task", help="target task (default: experience's) [target_task]")
    p.add_argument("--region-size", type=float, dest="region_size_m", help="[region_size_m]")
    p.add_argument("--params", type=json_dict, help="method parameters, JSON [params]")
    p.add_argument("--mapping", help="inter-task mapping (task methods) [mapping]")
    p.add_argument("--source", help="source checkpoint or representation name [source]")
    p.add_argument("--episodes", type=episode_range, metavar="A:B",
                   help="episode range [episodes]")
    p.add_argument("--last", type=int, help="only the last N tuples [last]")
    p.add_argument("--seed", type=int, help="seed of the target [seed] (default 0)")
    p.add_argument("--out", help="checkpoint to write (.npz) [out]")
    p.add_argument("--idle-timeout", type=float, dest="idle_timeout_s", metavar="S",
                   help="train after S s without a tuple, 0: off [idle_timeout_s]")
    p.add_argument("--end-grace", type=float, dest="end_grace_s", metavar="S",
                   help=f"wait for counted tuples after the end marker [end_grace_s] "
                        f"(default {d.end_grace_s})")
    return p


def parse_flags(argv: list[str] | None) -> dict:
    """The flags given (ROS arguments removed first); exits 2 if one is malformed."""
    flags = explicit_flags(build_parser(),
                           strip_ros_args(sys.argv[1:] if argv is None else argv))
    if "agents" in flags:
        flags["agents"] = tuple(flags["agents"])
    return flags


def parse_args(argv: list[str] | None) -> OfflineConfig:
    """The config of the flags alone (no ROS parameters), checked; exits 2 if bad."""
    cfg = OfflineConfig(**parse_flags(argv))
    try:
        check_config(cfg)
    except (ValueError, OSError) as e:
        build_parser().error(str(e).splitlines()[0])
    return cfg


def check_config(cfg: OfflineConfig) -> None:
    """ValueError saying what is wrong before any tuple is collected."""
    from keeper_agents.representations.base import resolve_params
    from keeper_agents.representations.registry import representation_class
    from keepaway_sim.ros.topics import keeper_index
    from transfer_tools.methods import get_method

    if not cfg.agents:
        raise ValueError("agents must name at least one keeper_<k>")
    for agent in cfg.agents:
        keeper_index(agent)
    method = get_method(cfg.method)
    resolve_params(representation_class(cfg.target).Params, cfg.target_params)
    if method.needs_source and not cfg.source.endswith(".npz"):
        raise ValueError(f"method {method.name} needs --source CHECKPOINT.npz")
    if cfg.source.endswith(".npz") and not Path(cfg.source).is_file():
        raise ValueError(f"source checkpoint {cfg.source!r} does not exist")
    if cfg.last is not None and cfg.last < 1:
        raise ValueError(f"--last must be >= 1, got {cfg.last}")
    if cfg.idle_timeout_s < 0 or cfg.end_grace_s < 0:
        raise ValueError("--idle-timeout and --end-grace must be >= 0")


def node_name(cfg: OfflineConfig) -> str:
    return f"offline_{cfg.agents[0]}" if cfg.agents else "offline_keeper"


def select_tuples(messages: list, cfg: OfflineConfig) -> list:
    """The transfer CLI's filters, in its order: episode range, then the last N."""
    if cfg.episodes is not None:
        lo, hi = cfg.episodes
        messages = [m for m in messages if lo <= m.episode <= hi]
    if cfg.last is not None:
        messages = messages[-cfg.last:]
    return messages


def train_offline(messages: list, cfg: OfflineConfig, say) -> tuple[Any, Path]:
    """Train the target from Experience messages exactly as `transfer` does; (result, path)."""
    from transfer_tools.errors import NoExperienceError
    from transfer_tools.experience import from_messages
    from transfer_tools.offline_run import run_transfer

    origin = ", ".join(f"/keepaway/{a}/experience" for a in cfg.agents)
    if not messages:
        raise NoExperienceError(f"{origin}: no experience tuples received")
    chosen = select_tuples(messages, cfg)
    if not chosen:
        raise NoExperienceError(f"{origin}: no experience tuples match episodes {cfg.episodes}")
    exp = from_messages(chosen, origin)
    used = sorted(set(exp.representation[exp.decisions].tolist()))
    say(f"received {origin}: {exp.summary()}; acted: {', '.join(used)}")
    result = run_transfer(cfg, exp, origin, say)
    out = cfg.out or str(Path("checkpoints") / f"{cfg.agents[0]}_{cfg.method}.npz")
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    return result, Path(result.target.save(out))


def missing_tuples(expected: dict[str, int], received: dict[str, int]) -> dict[str, int]:
    """Topic -> tuples the end marker counted that have not arrived."""
    return {t: n - received.get(t, 0) for t, n in expected.items() if received.get(t, 0) < n}


class OfflineKeeperNode:
    """Wires the experience subscriptions, the end-marker subscription and the train service."""

    def __init__(self, node, params, say):
        """node: the rclpy node; params: its NodeParams (the config in use: params.config)."""
        from keepaway_msgs.msg import Experience
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        from keepaway_sim.ros import topics as T

        self.cfg = cfg = params.config
        self.say = say
        self.node = node
        for name in ("idle_timeout_s", "end_grace_s"):
            params.handle(name, self.reconfigure)
        self.topics = [T.experience_topic(a) for a in cfg.agents]
        self.subs = [node.create_subscription(Experience, t, lambda m, t=t: self.on_tuple(t, m),
                                              T.READER_QOS) for t in self.topics]
        self.end_sub = node.create_subscription(
            String, END_TOPIC, self.on_end,
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.train_srv = node.create_service(
            Trigger, f"/keepaway/{cfg.agents[0]}/train_offline", self.on_train)
        self.tuples: list = []
        self.received = {t: 0 for t in self.topics}
        self.last_tuple = time.monotonic()
        self.expected: dict[str, int] | None = None  # counts of the end marker
        self.end_at = 0.0
        self.done: tuple[bool, str] | None = None  # (success, message) once trained

    def reconfigure(self, cfg: OfflineConfig) -> None:
        self.cfg = cfg
        self.say(f"idle timeout {cfg.idle_timeout_s:g} s, end grace {cfg.end_grace_s:g} s")

    def on_tuple(self, topic: str, msg) -> None:
        self.tuples.append(msg)
        self.received[topic] += 1
        self.last_tuple = time.monotonic()

    def on_end(self, msg) -> None:
        """End marker: the counts of our topics that the replay published."""
        try:
            counts = json.loads(msg.data)["topics"]
        except (ValueError, KeyError, TypeError):
            self.say(f"warning: ignoring a malformed end marker {msg.data[:80]!r}")
            return
        if self.expected is None:
            self.expected = {t: int(counts.get(t, 0)) for t in self.topics}
            self.end_at = time.monotonic()

    def on_train(self, request, response):
        """Trigger: train now on what arrived; rejected (node unchanged) while nothing did."""
        if not self.tuples:
            response.success, response.message = False, "rejected: no experience received yet"
            return response
        self.finish("service")
        ok, message = self.done
        if not ok:
            self.done = None  # keep running: more tuples may come, the next request may succeed
        response.success, response.message = ok, message
        return response

    def due(self) -> str | None:
        """Why training is due now (end marker complete or its grace over, idle), or None."""
        if self.expected is not None:
            missing = missing_tuples(self.expected, self.received)
            if not missing:
                return "end marker"
            if time.monotonic() - self.end_at > self.cfg.end_grace_s:
                self.say(f"warning: end marker counted tuples that never arrived: {missing}")
                return "end marker (incomplete)"
        idle = self.cfg.idle_timeout_s
        if idle and self.tuples and time.monotonic() - self.last_tuple > idle:
            return f"{idle:g} s without a tuple"
        return None

    def finish(self, why: str) -> None:
        """Train, save; the outcome goes to `done` (errors become its message)."""
        self.say(f"training after {len(self.tuples)} tuples ({why})")
        try:
            result, path = train_offline(self.tuples, self.cfg, self.say)
            self.done = (True, f"wrote checkpoint {path} ({result.target.name}, task "
                               f"{result.target.task.name})")
        except (ValueError, OSError, KeyError) as e:
            self.done = (False, f"not trained: {str(e).splitlines()[0]}")
        self.say(self.done[1] if self.done[0] else f"error: {self.done[1]}")


def main(argv: list[str] | None = None) -> int:
    """Entry point: collect until the end, train, write the checkpoint; 1 if training failed."""
    flags = parse_flags(argv)

    def say(text: str) -> None:
        print(f"offline_keeper: {text}", file=sys.stderr if text.startswith(("warning", "error"))
              else sys.stdout, flush=True)

    import rclpy
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    from keepaway_sim.ros.topics import use_fast_dds_profile
    from keepaway_sim.ros.wait_loop import WaitLoop

    use_fast_dds_profile()
    rclpy.init(args=sys.argv if argv is None else ["offline_keeper", *argv],
               signal_handler_options=SignalHandlerOptions.NO)
    try:
        node, params = declare_config(Node, node_name, OfflineConfig, RULES, flags,
                                      check_config, KINDS)
    except ConfigError as e:
        rclpy.try_shutdown()
        fail("offline_keeper", e)
    cfg = params.config
    keeper = OfflineKeeperNode(node, params, say)
    loop = WaitLoop(keeper.node, [*keeper.subs, keeper.end_sub])
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    say(f"collecting {', '.join(keeper.topics)} for {cfg.method} -> {cfg.target}")
    try:
        while not stop and keeper.done is None:
            loop.spin_once(0.1)
            why = keeper.due() if keeper.done is None else None
            if why:
                loop.take_all()
                keeper.finish(why)
        linger = time.monotonic() + 0.5  # let a train_offline response reach its client
        while keeper.done is not None and time.monotonic() < linger:
            loop.spin_once(0.05)
    finally:
        loop.close()
        keeper.node.destroy_node()
        rclpy.try_shutdown()
    if keeper.done is None:
        return 130
    return 0 if keeper.done[0] else 1


if __name__ == "__main__":
    sys.exit(main())
