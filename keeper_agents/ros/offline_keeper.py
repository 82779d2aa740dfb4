"""Offline-mode keeper: learns a representation from replayed experience, not by acting (issue 8).

Subscribes to /keepaway/<agent>/experience (keepaway_msgs/Experience), keeps the tuples in
arrival order and, when the replay ends, trains the target with the transfer method the
`transfer` CLI runs (same tuples, same seed -> same checkpoint), writes the checkpoint, exits 0.
The end: the replay's end marker (/keepaway_replay/end, once every tuple it counts arrived) or
the service /keepaway/<agent>/train_offline (std_srvs/Trigger). It gives up (exit 1, nothing
written) when the tuples the marker counted have not all arrived --end-grace s after it, or after
--idle-timeout s without a tuple and without the marker (counted from the start, so a replay
that never starts or dies halfway is reported, not half-trained on). Pipeline: `offline_keeper --agent keeper_0 ... & replay BAG --topics
/keepaway/keeper_0/experience --wait-subscribers 1`. One agent's tuples arrive in bag order; with
several agents, tuples of different topics keep their arrival order, which can differ from the
bag's, and order-dependent methods may then differ from `transfer` in the last digits.
"""

from __future__ import annotations

import json
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from keepaway_sim.cli.args import SEED, Parser, add_force, number
from keepaway_sim.outputs import check_output_file
from keepaway_sim.ros.node_params import STRS, Rule, explicit_flags
from keepaway_sim.ros.node_start import parse_node_flags, start_node
from transfer_tools.methods.offline_run import TransferSpec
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
    """give up after this many seconds without a tuple and without the end marker (0: never)"""
    end_grace_s: float = 10.0
    """after the end marker, wait this long for tuples it counts that did not arrive yet"""


# Ranges and what may change while collecting; every other field is read-only.
RULES = {
    "region_size_m": Rule(lo=0.0, hi=68.0),
    "seed": Rule(lo=0, hi=2**32 - 1),
    "last": Rule(lo=0, hi=10**12, none=0, note="0: all"),
    "idle_timeout_s": Rule(lo=0.0, hi=1e7, changeable=True),
    "end_grace_s": Rule(lo=0.0, hi=1e7, changeable=True),
}
KINDS = {"agents": STRS}  # never empty, so a string array (ROS has no typed empty array)


def build_parser() -> Parser:
    """The command-line flags: shorthands for the node's ROS parameters of the same names
    (flag dest = parameter name; --force is the command line's only)."""
    from transfer_tools.cli.common import episode_range, json_dict
    d = OfflineConfig()
    p = Parser(prog="offline_keeper", description=__doc__.splitlines()[0],
               epilog="Every flag but --force sets the ROS parameter of its name; --ros-args -p "
                      "NAME:=VALUE and --params-file FILE set them too (an explicit flag wins).")
    p.add_argument("--agent", action="append", dest="agents", help="keeper_<k>, repeatable "
                   "(default keeper_0) [agents]")
    p.add_argument("--method", default=d.method, help="transfer method (default %(default)s)")
    p.add_argument("--target", default=d.target, help="target representation")
    p.add_argument("--target-params", type=json_dict, default={}, help="JSON object")
    p.add_argument("--target-task", default="", help="target task (default: experience's)")
    p.add_argument("--region-size", type=number("[8, 68]"), default=0.0, dest="region_size_m")
    p.add_argument("--params", type=json_dict, default={}, help="method parameters, JSON")
    p.add_argument("--mapping", default="", help="inter-task mapping (task methods)")
    p.add_argument("--source", default="", help="source checkpoint or representation name")
    add_force(p)
    p.add_argument("--episodes", type=episode_range, metavar="A:B", help="episode range")
    p.add_argument("--last", type=number("[1, 1e12]", integer=True), help="only the last N tuples")
    p.add_argument("--seed", type=SEED, default=0, help="seed of the target")
    p.add_argument("--out", default="", help="checkpoint to write (.npz)")
    p.add_argument("--idle-timeout", type=number("[0, 1e7]"), default=0.0, dest="idle_timeout_s",
                   metavar="S", help="give up after S s without a tuple and without the replay's "
                   "end marker (0: wait forever)")
    p.add_argument("--end-grace", type=number("[0, 1e7]"), default=d.end_grace_s,
                   dest="end_grace_s",
                   metavar="S", help="wait for counted tuples after the end marker")
    return p


def parse_flags(argv: list[str] | None) -> tuple[dict, bool]:
    """(the flags given, --force) (ROS arguments removed first); exits 2 if one is malformed."""
    flags = explicit_flags(build_parser(),
                           strip_ros_args(sys.argv[1:] if argv is None else argv))
    force = bool(flags.pop("force", False))
    if "agents" in flags:
        flags["agents"] = tuple(flags["agents"])
    return flags, force


def check_run(cfg: OfflineConfig, force: bool) -> None:
    """check_config, and the checkpoint it writes must not replace a file unless forced."""
    check_config(cfg)
    source = cfg.source if cfg.source.endswith(".npz") else None
    check_output_file(output_path(cfg), [source], force)


def parse_args(argv: list[str] | None) -> OfflineConfig:
    """The config of the flags alone (no ROS parameters), checked; exits 2 if bad."""
    flags, force = parse_flags(argv)
    cfg = OfflineConfig(**flags)
    try:
        check_run(cfg, force)
    except (ValueError, OSError) as e:
        build_parser().error(str(e).splitlines()[0])
    return cfg


def output_path(cfg: OfflineConfig) -> Path:
    """The checkpoint the keeper writes (--out, else checkpoints/<agent>_<method>.npz)."""
    return Path(cfg.out or Path("checkpoints") / f"{cfg.agents[0]}_{cfg.method}.npz")


def check_config(cfg: OfflineConfig) -> None:
    """ValueError saying what is wrong before any tuple is collected."""
    from keepaway_sim.ros.topics import keeper_index
    from transfer_tools.methods.registry import get_method
    from transfer_tools.methods.offline_run import check_spec

    if not cfg.agents:
        raise ValueError("agents must name at least one keeper_<k>")
    for agent in cfg.agents:
        keeper_index(agent)
    method = get_method(cfg.method)
    check_spec(cfg)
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


def train_offline(messages: list, cfg: OfflineConfig, say) -> tuple[Any, Path]:
    """Train the target from Experience messages exactly as `transfer` does; (result, path)."""
    from transfer_tools.errors import NoExperienceError
    from transfer_tools.experience.filter import select_tuples
    from transfer_tools.experience.table import from_messages
    from transfer_tools.methods.offline_run import run_transfer

    origin = ", ".join(f"/keepaway/{a}/experience" for a in cfg.agents)
    if not messages:
        raise NoExperienceError(f"{origin}: no experience tuples received")
    chosen = select_tuples(messages, cfg.episodes, cfg.last)
    if not chosen:
        raise NoExperienceError(f"{origin}: no experience tuples match episodes {cfg.episodes}")
    exp = from_messages(chosen, origin)
    used = sorted(set(exp.representation[exp.decisions].tolist()))
    say(f"received {origin}: {exp.summary()}; acted: {', '.join(used)}")
    result = run_transfer(cfg, exp, origin, say)
    return result, Path(result.target.save(output_path(cfg)))


def missing_tuples(expected: dict[str, int], received: dict[str, int]) -> dict[str, int]:
    """Topic -> tuples the end marker counted that have not arrived."""
    return {t: n - received.get(t, 0) for t, n in expected.items() if received.get(t, 0) < n}


class EndWatch:
    """When collecting ends (the non-ROS core of the node's timing): tuples and the replay's end
    marker arrive; `verdict` says whether to train now, give up, or keep waiting."""

    def __init__(self, topics: list[str], idle_timeout_s: float, end_grace_s: float,
                 clock=time.monotonic):
        self.clock = clock
        self.idle_timeout_s, self.end_grace_s = idle_timeout_s, end_grace_s
        self.received = {t: 0 for t in topics}
        self.last_tuple = clock()  # the idle time counts from the start, not the first tuple
        self.expected: dict[str, int] | None = None  # counts of the end marker
        self.end_at = 0.0

    def tuple_arrived(self, topic: str) -> None:
        self.received[topic] += 1
        self.last_tuple = self.clock()

    def end_marker(self, counts: dict) -> None:
        """The replay published counts[topic] tuples on each topic (first marker wins)."""
        if self.expected is None:
            self.expected = {t: int(counts.get(t, 0)) for t in self.received}
            self.end_at = self.clock()

    def verdict(self) -> tuple[bool, str] | None:
        """(True, why) to train now, (False, why) to give up untrained, None to keep waiting."""
        got = sum(self.received.values())
        if self.expected is not None:
            missing = missing_tuples(self.expected, self.received)
            if not missing:
                return True, "end marker"
            if self.clock() - self.end_at > self.end_grace_s:
                return False, (f"the replay's end marker counted {sum(self.expected.values())} "
                               f"tuples, {got} arrived (missing {missing}) within "
                               f"{self.end_grace_s:g} s; not trained on a part")
            return None
        idle = self.idle_timeout_s
        if idle and self.clock() - self.last_tuple > idle:
            if not got:
                return False, f"no experience tuple in {idle:g} s (is a replay publishing?)"
            return False, (f"{got} tuples, then {idle:g} s without a tuple and without the "
                           f"replay's end marker (did the replay die?); not trained on a part "
                           f"of unknown size")
        return None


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
        self.watch = EndWatch(self.topics, cfg.idle_timeout_s, cfg.end_grace_s)
        self.done: tuple[bool, str] | None = None  # (success, message) once trained

    def reconfigure(self, cfg: OfflineConfig) -> None:
        """New timeouts apply to the waiting under way."""
        self.cfg = cfg
        self.watch.idle_timeout_s, self.watch.end_grace_s = cfg.idle_timeout_s, cfg.end_grace_s
        self.say(f"idle timeout {cfg.idle_timeout_s:g} s, end grace {cfg.end_grace_s:g} s")

    def on_tuple(self, topic: str, msg) -> None:
        self.tuples.append(msg)
        self.watch.tuple_arrived(topic)

    def on_end(self, msg) -> None:
        """End marker: the counts of our topics that the replay published."""
        try:
            counts = json.loads(msg.data)["topics"]
        except (ValueError, KeyError, TypeError):
            self.say(f"warning: ignoring a malformed end marker {msg.data[:80]!r}")
            return
        if not isinstance(counts, dict):
            self.say(f"warning: ignoring a malformed end marker {msg.data[:80]!r}")
            return
        try:
            self.watch.end_marker(counts)
        except (TypeError, ValueError):
            self.say(f"warning: ignoring a malformed end marker {msg.data[:80]!r}")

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
        """Why training is due now (end marker complete), or None; giving up sets `done`."""
        verdict = self.watch.verdict()
        if verdict is None:
            return None
        train, why = verdict
        if train:
            return why
        self.done = (False, f"not trained: {why}")
        self.say(f"error: {self.done[1]}")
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
    flags, force = parse_node_flags(argv, parse_flags)

    def say(text: str) -> None:
        print(f"offline_keeper: {text}", file=sys.stderr if text.startswith(("warning", "error"))
              else sys.stdout, flush=True)

    import rclpy

    from keepaway_sim.ros.wait_loop import WaitLoop

    node, params, _ = start_node("offline_keeper", argv, flags, OfflineConfig, RULES, node_name,
                                 lambda c: check_run(c, force), kinds=KINDS,
                                 name_from_params_file=True)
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
