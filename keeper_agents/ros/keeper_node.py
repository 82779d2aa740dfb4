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
import math
import os
import signal
import sys
import threading
import time
from dataclasses import dataclass

import numpy as np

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
    shutdown_timeout_s: float = 15.0
    """after SIGINT/SIGTERM, exit even if flushing, saving or rclpy shutdown is not done"""


def parse_args(argv: list[str] | None) -> KeeperConfig:
    """Parse the command line (ROS arguments removed first); exits 2 with a message if bad."""
    d = KeeperConfig()
    p = argparse.ArgumentParser(prog="keeper", description=__doc__.splitlines()[0])
    p.add_argument("--agent", default=d.agent, help="keeper_<k> (default %(default)s)")
    p.add_argument("--task", default=d.task)
    p.add_argument("--region-size", type=float, default=d.region_size_m, dest="region_size_m")
    p.add_argument("--representation", "-r", default=d.representation)
    p.add_argument("--params", default=d.params, help="JSON object of parameters")
    p.add_argument("--seed", type=int, default=d.seed)
    p.add_argument("--policy", default=d.policy, help="benchmark policy instead of learning")
    p.add_argument("--checkpoint", default=d.checkpoint, help="start from this checkpoint")
    p.add_argument("--checkpoint-out", default=d.checkpoint_out, help="default save path")
    p.add_argument("--save-on-exit", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--learn", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--min-subscribers", type=int, default=d.min_subscribers,
                   help="readers of its decisions before joining (with a recorder: 2)")
    p.add_argument("--simulator-timeout", type=float, default=d.simulator_timeout_s,
                   dest="simulator_timeout_s", metavar="S",
                   help="exit 1 after S s without the simulator (0: wait forever; "
                        "default %(default)s)")
    p.add_argument("--checkpoint-every", type=int, default=d.checkpoint_every, metavar="N",
                   help="write the checkpoint every N episodes (0: at exit only; "
                        "default %(default)s)")
    p.add_argument("--shutdown-timeout", type=float, default=d.shutdown_timeout_s,
                   dest="shutdown_timeout_s", metavar="S",
                   help="longest shutdown after a signal, s (default %(default)s)")
    from rclpy.utilities import remove_ros_args
    args = p.parse_args(remove_ros_args(sys.argv[1:] if argv is None else argv))
    cfg = KeeperConfig(**vars(args))
    for name in ("simulator_timeout_s", "shutdown_timeout_s"):
        value = getattr(cfg, name)
        if not math.isfinite(value) or value < 0:
            p.error(f"--{name[:-2].replace('_', '-')} must be a finite number >= 0, got {value}")
    if cfg.shutdown_timeout_s == 0:
        p.error("--shutdown-timeout must be > 0")
    if cfg.checkpoint_every < 0:
        p.error(f"--checkpoint-every must be >= 0, got {cfg.checkpoint_every}")
    if cfg.min_subscribers < 1:
        p.error(f"--min-subscribers must be >= 1, got {cfg.min_subscribers}")
    try:
        build_actor_parts(cfg)
    except (ValueError, OSError) as e:
        p.error(str(e))
    return cfg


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

    def __init__(self, cfg: KeeperConfig, parts):
        """parts: build_actor_parts(cfg), (task, index, seed, representation or policy)."""
        from keepaway_msgs.msg import AgentState, Decision, Experience
        from keepaway_msgs.srv import SaveCheckpoint, SwapRepresentation
        from rclpy.node import Node

        from keepaway_sim.ros import topics as T
        from keeper_agents.ros.actors import LearningActor, PolicyActor
        from keeper_agents.ros.checkpointer import Checkpointer

        self.cfg = cfg
        self.task, self.index, self.seed, made = parts
        if cfg.policy:
            self.actor = PolicyActor(made, self.on_experience)
        else:
            self.actor = LearningActor(made, cfg.learn, self.on_experience)
            made.explore = cfg.learn
        self.node = node = Node(cfg.agent)
        self.log = node.get_logger()
        node.declare_parameter("agent", cfg.agent)
        node.declare_parameter("representation", self.actor.name)
        node.add_on_set_parameters_callback(self.on_set_parameters)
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
        self.node.set_parameters([rclpy_parameter("representation", new.name)])
        self.reply(header, True, f"swapped {old.name} -> {new.name} ({plan.method}) after "
                                 f"{self.decisions} decisions")

    def reply(self, header, success: bool, message: str) -> None:
        if success:
            self.log.info(message)
        else:
            self.log.warning(message)
        if header is not None:
            response = self.swap_types.Response(success=success, message=message)
            self.swap_srv.send_response(response, header)

    def on_set_parameters(self, params):
        """`representation` set: a fresh swap (answered in the log); others are read-only."""
        from rcl_interfaces.msg import SetParametersResult
        for p in params:
            if p.name == "representation":
                if p.value == self.actor.name:
                    continue
                try:
                    from keeper_agents.ros.swap import check_name
                    check_name(str(p.value))  # the rest is checked off the decision thread
                    self.start_swap(str(p.value), "", "fresh", "", None)
                except Exception as e:  # noqa: BLE001 - becomes the parameter's rejection
                    return SetParametersResult(successful=False, reason=str(e))
            elif p.name == "agent":
                return SetParametersResult(successful=False, reason="agent is read-only")
        return SetParametersResult(successful=True)

    # ---- checkpoints ------------------------------------------------------------------------
    def checkpoint_path(self, path: str = "") -> str:
        return path or self.cfg.checkpoint_out or os.path.join("checkpoints",
                                                               f"{self.cfg.agent}.npz")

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


def rclpy_parameter(name: str, value):
    from rclpy.parameter import Parameter
    return Parameter(name, value=value)


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the keeper until SIGINT/SIGTERM (or the simulator is gone longer than
    --simulator-timeout: exit 1), then save its checkpoint; shutdown is bounded."""
    cfg = parse_args(argv)
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    from keepaway_sim.ros.topics import use_fast_dds_profile
    from keepaway_sim.ros.wait_loop import WaitLoop

    use_fast_dds_profile()
    rclpy.init(args=sys.argv if argv is None else ["keeper", *argv],
               signal_handler_options=SignalHandlerOptions.NO)
    parts = build_actor_parts(cfg)
    warm_up(cfg, parts[0], parts[3])
    keeper = KeeperNode(cfg, parts)
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    from keepaway_sim.ros.processes import end_with_ros2_parent
    end_with_ros2_parent()  # real `ros2 run`/`ros2 launch` forward no SIGTERM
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
        if cfg.save_on_exit and keeper.actor.representation is not None:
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
