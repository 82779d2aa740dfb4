"""`ros2 run keepaway keeper`: one keeper as its own process (issue 5).

Subscribes to /keepaway/<agent>/state, publishes a Decision when asked and one Experience per
decision plus a terminal one per episode. Its representation can be swapped while it runs (service
/keepaway/<agent>/swap_representation or the `representation` parameter): the new one is prepared
in a background thread while the old one keeps acting, then swapped in between two decisions.
"""

from __future__ import annotations

import argparse
import array
import copy
import json
import math
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass

import numpy as np

from keepaway_sim.ros.node_params import Rule, config_from_flags, explicit_flags, fail
from keepaway_sim.ros.node_start import parse_node_flags, start_node
from keeper_agents.ros.patience import Patience


@dataclass(frozen=True)
class KeeperConfig:
    """What a keeper node is run with."""

    agent: str = "keeper_0"
    """agent id keeper_<k>: picks the topics and the seed"""
    task: str = "3v2"
    """NvM task name"""
    region_size_m: float = 20.0
    """side of the square region (m)"""
    representation: str = "cmac"
    """registered representation name"""
    params: str = ""
    """JSON object of representation parameters"""
    seed: int = 0
    """run seed; the keeper's own seed is derived from it and k as in the in-process trainer"""
    policy: str = ""
    """act with this benchmark policy instead of learning (hand_coded, random, always_hold)"""
    checkpoint: str = ""
    """start from this checkpoint"""
    checkpoint_out: str = ""
    """default checkpoint path (save service, shutdown); "" = checkpoints/<agent>.npz"""
    save_on_exit: bool = True
    """write the checkpoint when the node stops"""
    learn: bool = True
    """learn from experience (off: greedy evaluation)"""
    min_subscribers: int = 1
    """readers the Decision topic must have before the keeper joins (simulator + recorder: 2);
    the Experience topic needs one fewer"""
    simulator_timeout_s: float = 600.0
    """give up (exit 1) after this long without a state from the simulator or, before joining,
    without the readers it needs; 0 = wait forever. Waiting is logged."""
    checkpoint_every: int = 50
    """write the checkpoint every N finished episodes, off the decision path (0: only at exit)"""
    shutdown_timeout_s: float = 45.0
    """after SIGINT/SIGTERM, exit even if flushing, saving or rclpy shutdown is not done"""
    force: bool = False
    """start even though checkpoint_out exists (an earlier result, replaced at the first save);
    without it that is refused, unless it is the --checkpoint started from (continuing)"""


# Ranges and what may change while the keeper runs; every other field is read-only.
RULES = {
    "region_size_m": Rule(lo=8.0, hi=1000.0),
    "representation": Rule(changeable=True, note="a change swaps in a fresh one"),
    "params": Rule(changeable=True, note="a change swaps in a fresh representation"),
    "seed": Rule(lo=0),
    "checkpoint_out": Rule(changeable=True),
    "save_on_exit": Rule(changeable=True),
    "learn": Rule(changeable=True),
    "min_subscribers": Rule(lo=1, hi=1000),
    "simulator_timeout_s": Rule(lo=0.0, hi=1e7),
    "checkpoint_every": Rule(lo=0),
    "shutdown_timeout_s": Rule(lo=0.001, hi=1e6),
}


def build_parser() -> argparse.ArgumentParser:
    """The command-line flags: shorthands for the node's ROS parameters of the same names."""
    d = KeeperConfig()
    p = argparse.ArgumentParser(
        prog="keeper", description=__doc__.splitlines()[0],
        epilog="Every flag sets the ROS parameter named in brackets; --ros-args -p NAME:=VALUE "
               "and --params-file FILE set them too (an explicit flag wins).")
    p.add_argument("--agent", help=f"keeper_<k>, also the node's name [agent] "
                                   f"(default {d.agent})")
    p.add_argument("--task", help=f"[task] (default {d.task})")
    p.add_argument("--region-size", type=float, dest="region_size_m",
                   help=f"[region_size_m] (default {d.region_size_m})")
    p.add_argument("--representation", "-r", help=f"[representation] "
                                                   f"(default {d.representation})")
    p.add_argument("--params", help="JSON object of parameters [params]")
    p.add_argument("--seed", type=int, help=f"[seed] (default {d.seed})")
    p.add_argument("--policy", help="benchmark policy instead of learning [policy]")
    p.add_argument("--checkpoint", help="start from this checkpoint [checkpoint]")
    p.add_argument("--checkpoint-out", help="default save path [checkpoint_out]")
    p.add_argument("--save-on-exit", action=argparse.BooleanOptionalAction,
                   help="[save_on_exit] (default on)")
    p.add_argument("--learn", action=argparse.BooleanOptionalAction, help="[learn] (default on)")
    p.add_argument("--min-subscribers", type=int,
                   help="readers of its decisions before joining (with a recorder: 2) "
                        f"[min_subscribers] (default {d.min_subscribers})")
    p.add_argument("--simulator-timeout", type=float, dest="simulator_timeout_s", metavar="S",
                   help="exit 1 after S s without the simulator, 0: wait forever "
                        f"[simulator_timeout_s] (default {d.simulator_timeout_s})")
    p.add_argument("--checkpoint-every", type=int, metavar="N",
                   help="write the checkpoint every N episodes, 0: at exit only "
                        f"[checkpoint_every] (default {d.checkpoint_every})")
    p.add_argument("--shutdown-timeout", type=float, dest="shutdown_timeout_s", metavar="S",
                   help="longest shutdown after a signal, s [shutdown_timeout_s] "
                        f"(default {d.shutdown_timeout_s})")
    p.add_argument("--force", action=argparse.BooleanOptionalAction,
                   help="replace an existing --checkpoint-out of an earlier run [force] "
                        "(default off; continuing from it: --checkpoint SAME_PATH)")
    return p


def parse_flags(argv: list[str] | None) -> dict:
    """The flags given (ROS arguments removed first); exits 2 with a message if bad."""
    from rclpy.utilities import remove_ros_args
    return explicit_flags(build_parser(), remove_ros_args(sys.argv[1:] if argv is None else argv))


def parse_args(argv: list[str] | None) -> KeeperConfig:
    """The config of the flags alone (no ROS parameters), checked; exits 2 if bad."""
    cfg = config_from_flags("keeper", KeeperConfig, RULES, parse_flags(argv), check_config)
    try:
        check_checkpoint_out(cfg)
        build_actor_parts(cfg)
    except (ValueError, OSError) as e:
        fail("keeper", str(e).splitlines()[0])
    return cfg


def check_config(cfg: KeeperConfig) -> None:
    """ValueError for settings that cannot be used (cheap: no representation is built)."""
    from keepaway_sim import TaskConfig
    from keepaway_sim.ros.topics import keeper_index
    task = TaskConfig.from_name(cfg.task, cfg.region_size_m)
    if keeper_index(cfg.agent) >= task.n_keepers:
        raise ValueError(f"{cfg.agent} does not exist in {task.name} "
                         f"(keepers 0..{task.n_keepers - 1})")


def default_checkpoint_out(cfg: KeeperConfig) -> str:
    return cfg.checkpoint_out or os.path.join("checkpoints", f"{cfg.agent}.npz")


def check_checkpoint_out(cfg: KeeperConfig) -> None:
    """ValueError at start if the keeper would replace an earlier result: an existing
    checkpoint_out that is not the checkpoint it continues from, without force."""
    writes = cfg.save_on_exit or cfg.checkpoint_every > 0
    path = default_checkpoint_out(cfg)
    if cfg.policy or not writes or cfg.force or not os.path.lexists(path):
        return
    if cfg.checkpoint and os.path.realpath(cfg.checkpoint) == os.path.realpath(path):
        return
    raise ValueError(f"checkpoint_out {path}: already exists (an earlier result); pass "
                     f"--force to replace it, or --checkpoint {path} to continue from it")


def build_actor_parts(cfg: KeeperConfig):
    """(task, keeper index, seed, representation or policy) from the config; ValueError if bad."""
    from keepaway_sim import TaskConfig, make_policy
    from keepaway_sim.ros.topics import keeper_index
    from keeper_agents.trainer import keeper_seeds  # the trainer's seeds; no torch import

    task = TaskConfig.from_name(cfg.task, cfg.region_size_m)
    k = keeper_index(cfg.agent)
    if k >= task.n_keepers:
        raise ValueError(f"{cfg.agent} does not exist in {task.name} "
                         f"(keepers 0..{task.n_keepers - 1})")
    seed = keeper_seeds(cfg.seed, task.n_keepers)[k]
    if cfg.policy:
        return task, k, seed, make_policy(cfg.policy, task, seed)
    # the representations (torch among them) load only when the keeper learns
    from keeper_agents.representations import load_representation
    from keeper_agents.ros import swap as S
    if cfg.checkpoint:
        return task, k, seed, load_representation(cfg.checkpoint, task)
    plan = S.check_request(cfg.representation, cfg.params, S.FRESH, "")
    return task, k, seed, S.prepare(plan, task, seed)


def weights_digest(rep) -> str:
    """SHA-256 over a representation's learned arrays (names, dtypes, shapes, bytes): logged
    when a keeper starts from a checkpoint, so a restart can be checked against the file."""
    import hashlib
    h = hashlib.sha256()
    for key, a in sorted(rep.state_arrays().items()):
        a = np.ascontiguousarray(a)
        h.update(f"{key}:{a.dtype}:{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def warm_up(cfg: KeeperConfig, task, made) -> None:
    """Act and learn once with a throwaway twin, so JIT compilation never delays a decision."""
    state = np.ones(task.n_state_vars)
    if cfg.policy:
        from keepaway_sim import make_policy
        make_policy(cfg.policy, task, 0)(state)
        return
    warm_up_representation(made, task)


def warm_up_representation(rep, task) -> None:
    """Exercise a fresh twin of `rep` (same class and parameters); `rep` itself is untouched."""
    from keeper_agents.representations import make_representation
    state = np.ones(task.n_state_vars)
    twin = make_representation(rep.name, task, rep.params, 0)
    a = twin.act(state)
    twin.q_values(state)
    twin.learn(state, a, 1, state, a)
    twin.learn(state, a, 1, None, None)


class KeeperNode:
    """Wires one keeper's subscription, publishers, services and the swap guard condition."""

    def __init__(self, node, params, parts):
        """node: the rclpy node; params: its NodeParams (the config in use: params.config);
        parts: build_actor_parts(config), (task, index, seed, representation or policy)."""
        from keepaway_msgs.msg import AgentState, Decision, Experience
        from keepaway_msgs.srv import SaveCheckpoint, SwapRepresentation

        from keepaway_sim.ros import topics as T
        from keeper_agents.ros.actors import LearningActor, PolicyActor
        from keeper_agents.ros.checkpointer import Checkpointer

        self.params = params
        self.cfg = cfg = params.config
        self.task, self.index, self.seed, made = parts
        if cfg.policy:
            self.actor = PolicyActor(made, self.on_experience)
        else:
            self.actor = LearningActor(made, cfg.learn, self.on_experience)
            made.explore = cfg.learn
        self.node = node
        self.log = node.get_logger()
        params.handle("representation", self.on_representation_set, self.check_swap)
        params.handle("params", self.on_representation_set, self.check_swap)
        params.handle("learn", self.on_learn_set, self.check_learn)
        for name in ("checkpoint_out", "save_on_exit"):  # read from self.cfg when used
            params.handle(name, self.reconfigure)
        a = cfg.agent
        self.state_sub = None  # created by join(): the simulator starts once it exists
        self.state_args = (AgentState, T.state_topic(a), self.on_state, T.READER_QOS)
        self.decision_pub = node.create_publisher(Decision, T.decision_topic(a), T.DECISION_QOS)
        self.experience_pub = node.create_publisher(Experience, T.experience_topic(a),
                                                    T.STREAM_QOS)
        self.swap_srv = node.create_service(  # answered later by on_swap_request (deferred)
            SwapRepresentation, f"/keepaway/{a}/swap_representation", lambda req, resp: resp)
        self.save_srv = node.create_service(SaveCheckpoint, f"/keepaway/{a}/save_checkpoint",
                                            self.on_save)
        self.swap_ready = node.create_guard_condition(self.on_swap_ready)
        self.decision = Decision(agent=a)
        self.experience = Experience(agent=a, task=self.task.name,
                                     num_keepers=self.task.n_keepers,
                                     num_takers=self.task.n_takers,
                                     region_size_m=self.task.region_size_m)
        self.swap_types = SwapRepresentation
        self.current = None  # the AgentState being handled
        self.episode = -1
        self.decisions = self.states = self.swaps = 0
        self.t_decide = self.t_publish = 0.0
        self.pending = None  # (header or None, thread result) while a swap is being prepared
        # the representation's parameters in use (JSON object as given; reported on swaps)
        self.acting_params = json.loads(cfg.params) if cfg.params.strip() and not (
            cfg.policy or cfg.checkpoint) else {}
        self.pending_exp = None
        self.simulator = Patience(f"the simulator's states on {T.state_topic(a)}",
                                  cfg.simulator_timeout_s, self.log.info)
        self.episodes_done = 0
        self.checkpointer = None
        if cfg.checkpoint_every and self.actor.representation is not None:
            self.checkpointer = Checkpointer(self.checkpoint_path(), self.log.info,
                                             self.log.warning)

    # ---- hot path ---------------------------------------------------------------------------
    def on_state(self, msg) -> None:
        """AgentState -> decision (if due) -> Decision, then its Experience; episode ends."""
        self.current = msg
        self.states += 1
        self.simulator.heard()
        if msg.episode != self.episode:
            self.actor.drop_trajectory()  # a new episode without the old one's end: start over
            self.episode = msg.episode
        if msg.end_reason:
            self.actor.end_episode(msg.reward, msg.cycle)
            self.episode = -1
            self.episodes_done += 1
            if self.checkpointer and self.episodes_done % self.cfg.checkpoint_every == 0:
                self.checkpointer.submit(self.actor.representation)
            return
        if not msg.must_decide:
            return
        t0 = time.perf_counter()
        action = self.actor.decide(np.frombuffer(msg.state, dtype=np.float64), msg.reward)
        t1 = time.perf_counter()
        d = self.decision
        d.episode, d.cycle, d.action = msg.episode, msg.cycle, action
        self.decision_pub.publish(d)
        self.decisions += 1
        if self.pending_exp is not None:
            self.experience_pub.publish(self.pending_exp)
            self.pending_exp = None
        self.t_decide += t1 - t0
        self.t_publish += time.perf_counter() - t1

    def readers_matched(self) -> bool:
        n = self.cfg.min_subscribers
        return (self.decision_pub.get_subscription_count() >= n
                and self.experience_pub.get_subscription_count() >= n - 1)

    def join(self, stop: list, loop) -> bool:
        """Subscribe to the state once every reader (e.g. the recorder) has matched our topics,
        so nothing we publish is missed by them; services are served meanwhile (`loop`).
        False: stopped, or gave up waiting (logged)."""
        n = self.cfg.min_subscribers
        readers = Patience(f"the readers of its topics ({n} of {self.decision_pub.topic_name}, "
                           f"{n - 1} of {self.experience_pub.topic_name}: the simulator"
                           f"{' and the recorder' if n > 1 else ''})",
                           self.cfg.simulator_timeout_s, self.log.info)
        while not stop and not self.readers_matched():
            if readers.check():
                self.log.error(f"{readers.give_up_message()}: not joining")
                return False
            loop.spin_once(0.05)
        self.state_sub = self.node.create_subscription(*self.state_args)
        loop.add_subscription(self.state_sub)
        self.simulator.heard()
        return not stop

    def flush(self, timeout_s: float) -> bool:
        """Wait (timeout_s in all) until every reader (e.g. the recorder) acknowledged our
        decisions and experience; False if some were not (a reader gone or too slow)."""
        from rclpy.duration import Duration
        deadline = time.monotonic() + timeout_s
        acked = True
        for pub in (self.decision_pub, self.experience_pub):
            left = max(0.0, deadline - time.monotonic())
            acked = pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))) and acked
        if not acked:
            self.log.warning(f"not every reader acknowledged everything within {timeout_s:g} s")
        return acked

    def stats(self) -> str:
        """One line: states taken, decisions, mean time to decide and to publish."""
        n = max(self.decisions, 1)
        return (f"{self.cfg.agent}: {self.states} states, {self.decisions} decisions, "
                f"decide {1e6 * self.t_decide / n:.0f} us, publish decision+experience "
                f"{1e6 * self.t_publish / n:.0f} us per decision")

    def on_experience(self, state, action, reward, q_values, terminal) -> None:
        """SmdpKeeper hook: fill the Experience (published after the Decision went out)."""
        cur, e = self.current, self.experience
        e.stamp = cur.stamp
        e.episode, e.cycle, e.reward, e.terminal = cur.episode, cur.cycle, int(reward), terminal
        e.representation = self.actor.name
        if terminal:
            e.state, e.action, e.q_values, e.q_chosen = array.array("d"), -1, array.array("d"), \
                math.nan
            self.experience_pub.publish(e)
            return
        e.state, e.action = cur.state, int(action)
        if q_values is None:
            e.q_values, e.q_chosen = array.array("d"), math.nan
        else:
            q = np.asarray(q_values, dtype=np.float64)
            e.q_values = array.array("d", q.tobytes())
            e.q_chosen = float(q[action])
        self.pending_exp = e

    # ---- swap -------------------------------------------------------------------------------
    def on_swap_request(self, request, header) -> None:
        """Deferred service: reject at once, or prepare in the background and answer on swap."""
        try:
            self.start_swap(request.representation, request.parameters, request.method,
                            request.source_path, header)
        except Exception as e:  # noqa: BLE001 - every failure becomes the response
            self.reply(header, False, f"rejected: {e}")

    def start_swap(self, name: str, parameters: str, method: str, source: str, header) -> None:
        """Refuse at once what needs no plugin to refuse (ValueError: nothing changes); check
        the rest and prepare in a thread: checking parameters imports the plugin (torch for nn),
        which must never delay a decision. The answer comes from on_swap_ready."""
        if self.actor.representation is None:
            raise ValueError(f"{self.cfg.agent} acts with the policy {self.actor.name!r}; "
                             "nothing to swap")
        if self.pending is not None:
            raise ValueError("a swap is already being prepared")
        from keeper_agents.ros import swap as S
        from keeper_agents.ros.preload import preload_for
        # the source of complexify: a snapshot, so the old one can go on learning meanwhile
        current = copy.deepcopy(self.actor.representation) \
            if S.normal_method(method) == "complexify" else None
        box: dict = {}
        self.pending = (header, box)

        def work():
            try:
                preload_for(name)  # torch's libraries, without holding the GIL
                box["plan"] = plan = S.check_request(name, parameters, method, source)
                box["rep"] = S.prepare(plan, self.task, self.seed, current, self.cfg.agent)
                warm_up_representation(box["rep"], self.task)
            except Exception as e:  # noqa: BLE001 - reported through the response
                box["error"] = e
            self.swap_ready.trigger()

        threading.Thread(target=work, name="swap-prepare", daemon=True).start()

    def on_swap_ready(self) -> None:
        """Guard condition: the prepared representation replaces the old one, between decisions."""
        header, box = self.pending
        self.pending = None
        try:
            if "error" in box:
                raise box["error"]
            new, plan = box["rep"], box["plan"]
            new.explore = self.cfg.learn
            old = self.actor.swap(new)
        except Exception as e:  # noqa: BLE001 - every failure becomes the response
            self.reply(header, False, f"rejected: {e}")
            return
        self.swaps += 1
        self.report_representation(plan)
        self.reply(header, True, f"swapped {old.name} -> {new.name} ({plan.method}) after "
                                 f"{self.decisions} decisions")

    def report_representation(self, plan=None) -> None:
        """The parameters say what the keeper acts with: after a swap, or a failed one."""
        name = self.actor.name
        if plan is not None:
            parameters = plan.params
        else:  # a failed swap: what it still acts with
            parameters = self.acting_params
        self.acting_params = parameters
        self.params.report(representation=name,
                           params=json.dumps(parameters, sort_keys=True) if parameters else "")
        self.cfg = self.params.config

    def reply(self, header, success: bool, message: str) -> None:
        if header is None and not success:  # a parameter's swap failed: say what acts
            self.report_representation()
        if success:
            self.log.info(message)
        else:
            self.log.warning(message)
        if header is not None:
            response = self.swap_types.Response(success=success, message=message)
            self.swap_srv.send_response(response, header)

    # ---- parameters -------------------------------------------------------------------------
    def check_swap(self, cfg: KeeperConfig) -> None:
        """A change of representation/params: ValueError if no fresh swap can start."""
        if self.actor.representation is None:
            raise ValueError(f"{cfg.agent} acts with the policy {self.actor.name!r}; "
                             "nothing to swap")
        if self.pending is not None:
            raise ValueError("a swap is already being prepared")
        from keeper_agents.ros import swap as S
        S.check_name(cfg.representation)  # the rest is checked off the decision thread
        if cfg.params.strip():
            try:
                parameters = json.loads(cfg.params)
            except json.JSONDecodeError as e:
                raise ValueError(f"params must be a JSON object: {e}") from None
            if not isinstance(parameters, dict):
                raise ValueError("params must be a JSON object")

    def on_representation_set(self, cfg: KeeperConfig) -> None:
        """Accepted: prepare the fresh representation (the parameters say the target; a failed
        preparation sets them back to what still acts)."""
        self.cfg = cfg
        self.start_swap(cfg.representation, cfg.params, "fresh", "", None)

    def check_learn(self, cfg: KeeperConfig) -> None:
        if self.actor.representation is None:
            raise ValueError(f"{cfg.agent} acts with the policy {self.actor.name!r}, which "
                             "never learns")

    def on_learn_set(self, cfg: KeeperConfig) -> None:
        """Learning on or off (off: greedy, no exploration), from the next decision on."""
        self.cfg = cfg
        self.actor.keeper.learning = cfg.learn
        self.actor.representation.explore = cfg.learn
        self.log.info(f"learning {'on' if cfg.learn else 'off (greedy)'}")

    def reconfigure(self, cfg: KeeperConfig) -> None:
        self.cfg = cfg

    # ---- checkpoints ------------------------------------------------------------------------
    def checkpoint_path(self, path: str = "") -> str:
        return path or default_checkpoint_out(self.cfg)

    def on_save(self, request, response):
        """SaveCheckpoint: write the current representation; failures become the message."""
        try:
            response.message = self.save(request.path)
            response.success = True
        except Exception as e:  # noqa: BLE001 - every failure becomes the response
            response.success, response.message = False, f"not saved: {e}"
        return response

    def save(self, path: str = "") -> str:
        rep = self.actor.representation
        if rep is None:
            raise ValueError(f"{self.cfg.agent} acts with a policy; nothing to save")
        return str(rep.save(self.checkpoint_path(path)))


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the keeper until SIGINT/SIGTERM (or the simulator is gone longer than
    --simulator-timeout: exit 1), then save its checkpoint; shutdown is bounded."""
    flags = parse_node_flags(argv, parse_flags)
    import rclpy

    from keepaway_sim.ros.wait_loop import WaitLoop

    def parts_of(cfg: KeeperConfig):
        check_checkpoint_out(cfg)
        return build_actor_parts(cfg)

    node, params, parts = start_node("keeper", argv, flags, KeeperConfig, RULES,
                                     lambda c: c.agent, check_config,
                                     name_from_params_file=True, then=parts_of)
    cfg = params.config
    warm_up(cfg, parts[0], parts[3])
    keeper = KeeperNode(node, params, parts)
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    rep = keeper.actor.representation
    origin = (f" from checkpoint {keeper.cfg.checkpoint} (weights sha256 {weights_digest(rep)})"
              if keeper.cfg.checkpoint and rep is not None else "")
    keeper.log.info(f"{keeper.cfg.agent} acting with {keeper.actor.name}{origin}")
    rc = 0
    loop = WaitLoop(keeper.node, [], guards=[keeper.swap_ready],
                    deferred={keeper.swap_srv: keeper.on_swap_request})
    try:
        if keeper.join(stop, loop):
            rc = run(keeper, stop, loop)
        elif not stop:
            rc = 1  # gave up waiting for its readers (logged)
        loop.close()
        bound_shutdown(cfg.shutdown_timeout_s)
        keeper.log.info(keeper.stats())
        if keeper.checkpointer:
            keeper.checkpointer.close(cfg.shutdown_timeout_s / 3)
        if keeper.cfg.save_on_exit and keeper.actor.representation is not None:
            keeper.log.info(f"saved {keeper.save()}")
        keeper.flush(cfg.shutdown_timeout_s / 3)
    finally:
        loop.close()
        keeper.node.destroy_node()
        rclpy.try_shutdown()
    # Everything is saved and shut down. Interpreter finalization (DDS teardown in C++
    # destructors, "no Python frame") was seen hanging past the watchdog under load: skip it.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(rc)


def run(keeper: KeeperNode, stop: list, loop) -> int:
    """Act until stopped (0) or the simulator has been silent past its timeout (1)."""
    while not stop:
        loop.spin_once(0.1)
        if keeper.simulator.check():
            keeper.log.error(f"{keeper.simulator.give_up_message()}: exiting "
                             "(--simulator-timeout 0 waits forever)")
            return 1
    return 0


def bound_shutdown(timeout_s: float) -> None:
    """Exit (1, with every thread's traceback on stderr) if shutting down takes over timeout_s:
    faulthandler's watchdog is a C thread, so it fires even if rclpy or DDS hold the GIL."""
    import faulthandler
    faulthandler.dump_traceback_later(timeout_s, exit=True)


if __name__ == "__main__":
    sys.exit(main())
