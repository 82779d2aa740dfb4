"""The simulator node's cycle loop: publish states, collect due decisions, step, report.

lockstep: wait on the wait set until every due decision of this cycle arrived. A keeper that
is alive (DDS liveliness of its decision writer) is waited for up to the silent timeout, however
slow; one that is not (killed, gone) is defaulted after the decision timeout (the short absent
timeout if it missed its previous decision too). realtime: one cycle per cycle_ms of wall time;
whatever did not arrive by the next tick is defaulted.

Simulated time (the stamps and /clock): the game's cycles plus one cycle per episode end, the
cycle in which the terminal states go out (the next episode starts in the cycle after). So every
state message has its own stamp, each batch of states follows the /clock message of its time, and
in realtime each tick publishes one /clock and one state per keeper.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np

from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.ros import topics as T
from keepaway_sim.ros.wait_loop import WaitLoop

END_CODES = {None: 0, "ball_out": 1, "taken": 2}


class SimLoop:
    """Runs a SimulatorNode's game to its stop condition; returns a summary dict."""

    def __init__(self, sim):
        self.sim = sim
        self.wait = WaitLoop(sim.node, [*sim.decision_subs, *sim.ready_subs],
                             events=sim.liveliness_events)
        self.stop = False
        n = sim.task.n_keepers
        self.absent = [False] * n
        self.defaulted = [0] * n
        self.durations: list[int] = []
        self.lateness_ms: list[float] = []
        self.t_game = self.t_publish = self.t_wait = 0.0
        cfg = sim.cfg
        self.max_cycles = int(round(cfg.hours * CYCLES_PER_HOUR)) if cfg.hours > 0 else 0

    def request_stop(self, *_args) -> None:
        self.stop = True

    def close(self) -> None:
        self.wait.close()

    # ---- publishing -------------------------------------------------------------------------
    def sim_cycles(self) -> int:
        """Simulated time in cycles: the game's cycles plus one per finished episode (its end)."""
        g = self.sim.game
        return g.total_cycles + g.episode

    def publish_states(self, end_reason: int) -> None:
        """/clock, then every agent's AgentState for the current cycle (terminal if end_reason)."""
        sim, g = self.sim, self.sim.game
        t0 = time.perf_counter()
        due = () if end_reason else g.deciding_keepers()
        episode, cycle, total = g.episode, g.cycle, self.sim_cycles()
        states = [g.state(k) for k in range(len(sim.states))]
        t1 = time.perf_counter()
        self.publish_clock(total)
        for k, msg in enumerate(sim.states):
            sim.views[k][:] = states[k]
            T.stamp_from_cycles(msg.stamp, total)
            msg.episode, msg.cycle = episode, cycle
            msg.must_decide = k in due
            msg.reward = g.reward_since_decision(k)
            msg.end_reason = end_reason
            sim.state_pubs[k].publish(msg)
        self.t_game += t1 - t0
        self.t_publish += time.perf_counter() - t1

    def publish_clock(self, sim_cycles: int) -> None:
        """/clock at sim_cycles; the field markers too every field_every game cycles (after a
        step: a reset's positions get none, as recorded_episodes expects)."""
        sim, g = self.sim, self.sim.game
        T.stamp_from_cycles(sim.clock.clock, sim_cycles)
        sim.clock_pub.publish(sim.clock)
        every = sim.cfg.field_every
        if every and g.cycle and g.total_cycles % every == 0:
            sim.field_pub.publish(sim.field.update(g.positions(), sim.clock.clock))

    def end_episode(self, reason: str) -> None:
        """Terminal states, the EpisodeSummary, a progress line; then the next episode."""
        sim, g = self.sim, self.sim.game
        code = END_CODES[reason]
        self.publish_states(code)
        msg = sim.summary_msg
        T.stamp_from_cycles(msg.stamp, self.sim_cycles())
        msg.episode, msg.duration_cycles = g.episode, g.cycle
        msg.duration_s = T.CYCLE_S * g.cycle
        msg.end_reason, msg.total_cycles = code, g.total_cycles
        sim.episode_pub.publish(msg)
        self.durations.append(g.cycle)
        if sim.cfg.json:
            print(json.dumps({"event": "episode", "episode": g.episode,
                              "duration_cycles": g.cycle, "end_reason": reason,
                              "total_cycles": g.total_cycles,
                              "received": dict(zip(sim.agents, sim.received)),
                              "defaulted": dict(zip(sim.agents, self.defaulted))}), flush=True)
        g.reset()

    # ---- cycles -----------------------------------------------------------------------------
    def collect(self, deadline: float) -> None:
        """Dispatch decisions until none is due or the deadline (perf_counter) passed."""
        sim = self.sim
        t0 = time.perf_counter()
        now = t0
        while sim.due and now < deadline and not self.stop:
            self.wait.spin_once(deadline - now)
            now = time.perf_counter()
        self.t_wait += now - t0

    def step(self) -> None:
        """Apply the collected actions (missing due keepers default and are counted)."""
        sim = self.sim
        t0 = time.perf_counter()
        res = sim.game.step(sim.actions)
        self.t_game += time.perf_counter() - t0
        for k in res.defaulted:
            self.defaulted[k] += 1
            sim.node.get_logger().warning(
                f"{sim.agents[k]} missed its decision in episode {sim.game.episode} cycle "
                f"{sim.game.cycle} ({self.defaulted[k]} so far); HoldBall",
                throttle_duration_sec=5.0)
        for k in range(len(self.absent)):
            if k in sim.actions:
                self.absent[k] = False
            elif k in res.defaulted:
                self.absent[k] = True
        if res.done:
            self.end_episode(res.end_reason)

    def begin_cycle(self) -> None:
        sim = self.sim
        sim.actions.clear()
        sim.due.clear()
        sim.due.update(sim.game.deciding_keepers())
        self.publish_states(0)

    def lockstep_cycle(self) -> None:
        self.begin_cycle()
        if self.sim.due:
            self.collect_lockstep()
            if self.stop and self.sim.due:
                return  # interrupted while waiting: the cycle is not played, nobody defaulted
        self.step()

    def collect_lockstep(self) -> None:
        """Dispatch decisions until none is due, or every keeper still due is dead past the
        decision (absent) timeout, or silent past the silent timeout although alive."""
        cfg, sim = self.sim.cfg, self.sim
        absent = all(self.absent[k] for k in sim.due)
        dead_s = cfg.absent_timeout_s if absent else cfg.decision_timeout_s
        silent_s = cfg.silent_timeout_s or math.inf
        t0 = now = time.perf_counter()
        said = False
        if not all(sim.is_alive(k) for k in sim.due):
            self.wait.spin_once(0)  # liveliness events and decisions already in: a zero
            now = time.perf_counter()  # timeout must not default a keeper that is back
        while sim.due and not self.stop:
            waited = now - t0
            live = [k for k in sim.due if sim.is_alive(k)]
            if waited >= (silent_s if live else dead_s):
                if live:
                    sim.node.get_logger().warning(
                        f"{', '.join(sim.agents[k] for k in live)} alive but silent for "
                        f"{waited:.1f} s (--silent-timeout); HoldBall")
                break
            if live and not said and waited >= cfg.decision_timeout_s:
                said = True
                sim.node.get_logger().info(
                    f"waiting for {', '.join(sim.agents[k] for k in live)}: alive, decision "
                    f"{waited:.1f} s late", throttle_duration_sec=5.0)
            limit = silent_s if live else dead_s
            # wake at least every 0.5 s: liveliness is re-checked even without an event
            self.wait.spin_once(min(limit - waited, 0.5))
            now = time.perf_counter()
        self.t_wait += now - t0

    def finished(self) -> bool:
        cfg, g = self.sim.cfg, self.sim.game
        return (self.stop or (cfg.episodes and len(self.durations) >= cfg.episodes)
                or (self.max_cycles and g.total_cycles >= self.max_cycles))

    def wait_for_keepers(self) -> None:
        """Wait until every keeper and reader (the recorder) has matched every topic, so the
        run loses nothing: logged while waiting; NotConnected after wait_keepers_s (0: never)."""
        sim = self.sim
        limit = sim.cfg.wait_keepers_s
        t0 = time.monotonic()
        next_say = t0 + 2.0
        while not sim.keepers_connected() and not self.stop:
            now = time.monotonic()
            if limit and now - t0 >= limit:
                raise NotConnected(f"not started: after {limit:g} s (--wait-keepers) still "
                                   f"missing {'; '.join(sim.missing())}")
            if now >= next_say:
                sim.node.get_logger().info(f"waiting for {'; '.join(sim.missing())}")
                next_say = now + 10.0
            self.wait.spin_once(0.05)
        end = time.monotonic() + 0.3
        while time.monotonic() < end and not self.stop:
            self.wait.spin_once(0.05)

    def run(self) -> dict:
        sim = self.sim
        warm_up(sim.task, sim.cfg.noise)
        self.wait_for_keepers()
        t0 = time.perf_counter()
        start_cycles = sim.game.total_cycles
        if sim.cfg.mode == "lockstep":
            while not self.finished():
                self.lockstep_cycle()
        else:
            self.run_realtime()
        wall = time.perf_counter() - t0
        unacked = self.wait_acked(sim.cfg.flush_timeout_s)
        return {**self.summary(sim.game.total_cycles - start_cycles, wall),
                "unacknowledged": unacked}

    def wait_acked(self, timeout_s: float) -> list[str]:
        """Block (timeout_s in all) until every reader acknowledged what was published, so
        the run does not end before the recorder has everything; the topics still not
        acknowledged (logged)."""
        sim = self.sim
        deadline = time.monotonic() + timeout_s
        unacked = []
        for pub in (*sim.state_pubs, sim.episode_pub, sim.clock_pub, sim.field_pub):
            left = max(0.0, deadline - time.monotonic())
            if not pub.wait_for_all_acked(rclpy_duration(left)):
                unacked.append(pub.topic_name)
        if unacked:
            sim.node.get_logger().warning(
                f"not acknowledged by every reader within {timeout_s:g} s (--flush-timeout): "
                f"{', '.join(unacked)}; a recording may lack their last messages")
        return unacked

    def run_realtime(self) -> None:
        """One cycle per cycle_ms; an episode's end takes its own tick (terminal states), the
        next episode starts at the tick after. cycle_ms is read while waiting: a new value
        (parameter) applies to the tick under way."""
        tick = time.perf_counter()  # start of the tick under way
        while not self.finished():
            self.lateness_ms.append(1000.0 * (time.perf_counter() - tick))
            self.begin_cycle()
            tick = self.wait_tick(tick)
            ended = len(self.durations)
            self.step()  # at the tick: the next states, or the terminal ones, go out now
            if len(self.durations) > ended and not self.finished():
                tick = self.wait_tick(tick)  # the terminal states' tick

    def wait_tick(self, start: float) -> float:
        """Dispatch decisions and requests until the tick that began at `start` is over; the
        start of the next one."""
        t0 = time.perf_counter()
        while not self.stop:  # at least one look, so a late tick still takes what is ready
            left = start + self.sim.cfg.cycle_ms / 1000.0 - time.perf_counter()
            self.wait.spin_once(min(max(0.0, left), MAX_WAIT_S))  # a signal waits no longer
            if left <= 0:
                break
        self.t_wait += time.perf_counter() - t0
        return start + self.sim.cfg.cycle_ms / 1000.0

    def summary(self, cycles: int, wall: float) -> dict:
        sim = self.sim
        d = np.array(self.durations, dtype=float)
        per = 1e6 / max(cycles, 1)
        out = {
            "config": {k: getattr(sim.cfg, k) for k in sim.cfg.__dataclass_fields__},
            "episodes": len(self.durations), "total_cycles": int(sim.game.total_cycles),
            "wall_s": wall, "cycles_per_s": cycles / wall if wall > 0 else 0.0,
            "x_real_time": cycles * T.CYCLE_S / wall if wall > 0 else 0.0,
            "durations": self.durations,
            "mean_hold_s": float(d.mean() * T.CYCLE_S) if d.size else 0.0,
            "received": dict(zip(sim.agents, sim.received)),
            "defaulted": dict(zip(sim.agents, self.defaulted)), "stale": sim.stale,
            "us_per_cycle": {"game": self.t_game * per, "publish": self.t_publish * per,
                             "wait": self.t_wait * per, "total": wall * per},
        }
        if self.lateness_ms:
            lat = np.array(self.lateness_ms)
            out["lateness_ms"] = {q: float(np.percentile(lat, p)) for q, p in
                                  (("p50", 50), ("p90", 90), ("p99", 99), ("p999", 99.9))}
            out["lateness_ms"].update(max=float(lat.max()), mean=float(lat.mean()),
                                      over_10ms=int((lat > 10).sum()), cycles=int(lat.size))
        return out


def warm_up(task, noise: bool) -> None:
    """Play a throwaway game for a while so JIT compilation is not timed as the first cycles."""
    from keepaway_sim import KeepawayGame
    game = KeepawayGame(task, seed=12345, noise=noise)
    for _ in range(300):
        res = game.step({k: 0 for k in game.deciding_keepers()})
        if res.done:
            game.reset()


MAX_WAIT_S = 0.2  # longest single wait: Ctrl-C (a Python handler) acts after it, not a cycle_ms


class NotConnected(RuntimeError):
    """The run cannot start: a keeper or a reader of its topics never matched."""


def rclpy_duration(seconds: float):
    from rclpy.duration import Duration
    return Duration(nanoseconds=int(seconds * 1e9))
