"""`ros2 run keepaway bringup`: simulator, N keeper processes and optionally the recorder.

The launch equivalent available here: every node is its own OS process; live progress from the
simulator's JSON lines; Ctrl-C or the end of the run stops them in order (simulator, keepers,
recorder); a process that dies is reported and a crashed keeper is restarted (from its checkpoint
file if it has one) and rejoins the running game.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import re
import signal
import sys
import threading
import time
from pathlib import Path

from keepaway_sim import TaskConfig
from keepaway_sim.clock import CYCLES_PER_HOUR
from keepaway_sim.ros.processes import Child, end_with_ros2_parent

# Signals that end a run the way Ctrl-C does: nodes stopped in order, bag closed, checkpoints saved.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def build_parser(prog: str = "bringup") -> argparse.ArgumentParser:
    from keepaway_sim.cli.args import SEED, Parser  # errors are one line: `prog: error: ...`
    p = Parser(prog=prog, description=__doc__.splitlines()[0])
    p.add_argument("--task", default="3v2", help="NvM (default %(default)s)")
    p.add_argument("--region-size", type=float, default=20.0)
    p.add_argument("--representation", "-r", default="cmac", help="keepers' representation")
    p.add_argument("--params", default="", help="JSON object of representation parameters")
    p.add_argument("--policy", default="", help="keepers act with a benchmark policy instead")
    p.add_argument("--seed", type=SEED, default=0, help="run seed, in [0, 2**32)")
    p.add_argument("--mode", choices=("lockstep", "realtime"), default="lockstep")
    p.add_argument("--episodes", type=int, default=0, help="stop after N episodes")
    p.add_argument("--hours", type=float, default=0.0, help="stop after H simulated hours")
    p.add_argument("--noise", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--decision-timeout", type=float, default=1.0, help="lockstep, s")
    p.add_argument("--record", nargs="?", const="", default=None, metavar="BAG",
                   help="record to BAG (default <out>/run.mcap)")
    p.add_argument("--out", default="", help="run directory: bag, checkpoints/, logs/ (default "
                   "runs/<UTC time>); one that already holds files (an earlier run) is refused "
                   "unless --force")
    p.add_argument("--force", action="store_true",
                   help="replace an earlier run in --out (and an existing --record bag): its "
                        "bag, checkpoints/keeper_*.npz and logs/*.log are deleted before the "
                        "run starts; other files there are left alone. There is no resuming: "
                        "a run directory holds one run")
    p.add_argument("--restarts", type=int, default=3, help="restarts per crashed keeper")
    p.add_argument("--checkpoint-every", type=int, default=50, metavar="N",
                   help="keepers write their checkpoint every N episodes; a restarted keeper "
                        "resumes from the last one (0: at exit only; default %(default)s)")
    p.add_argument("--silent-timeout", type=float, default=60.0, metavar="S",
                   help="lockstep: default a live keeper's decision after S s (0: never)")
    p.add_argument("--progress-every", type=float, default=2.0, help="seconds between lines")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON line")
    return p


def parse_args(argv: list[str] | None, prog: str = "bringup",
               spell=None) -> argparse.Namespace:
    """Parse and check every option before anything starts: bringup's own numbers, the run's
    outputs, then each child's command line with that child's own parser (representation,
    parameters, policy, task, timeouts...), so a bad option is one line at once, not futile
    restarts. `spell(message)`: the error as the caller's user spells options (the launch)."""
    p = build_parser(prog)
    if spell is not None:
        refuse = p.error
        p.error = lambda message: refuse(spell(message))
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    for name, low, strict in (("region_size", 0, True), ("hours", 0, False),
                              ("decision_timeout", 0, True), ("progress_every", 0, True)):
        value = getattr(args, name)
        if not math.isfinite(value) or value < low or (strict and value == low):
            p.error(f"--{name.replace('_', '-')} must be a finite number "
                    f"{'>' if strict else '>='} {low}, got {value}")
    for name in ("episodes", "restarts", "seed"):
        if getattr(args, name) < 0:
            p.error(f"--{name} must be >= 0, got {getattr(args, name)}")
    try:
        args.task_config = TaskConfig.from_name(args.task, args.region_size)
    except ValueError as e:
        p.error(str(e))
    if args.episodes <= 0 and args.hours <= 0:
        p.error("give --episodes N or --hours H (the run must end)")
    args.out = Path(args.out or time.strftime("runs/%Y%m%d_%H%M%S", time.gmtime()))
    if args.record == "":
        args.record = str(args.out / "run.mcap")
    error = check_outputs(args) or check_children(args)
    if error:
        p.error(error)
    return args


def bag_files(record: str) -> list[Path]:
    """The files the recorder writes for `--record` (its MCAP file and metadata.yaml)."""
    from transfer_tools.bag.layout import output_files
    return [f for f in output_files(Path(record), with_metadata=True) if f is not None]


def check_outputs(args) -> str | None:
    """Why the run may not write where it would (an earlier run's bag, checkpoints or logs in
    --out, an existing bag at --record) unless --force, else None. Nothing is changed here."""
    from keepaway_sim.outputs import OutputError, check_output_dir, check_output_file
    try:
        check_output_dir(args.out, force=args.force, option="--out")
        if args.record:
            check_output_file(args.record, force=args.force, option="--record", folder_ok=True)
            for f in bag_files(args.record):
                check_output_file(f, force=args.force, option="--record")
    except OutputError as e:
        return str(e)
    return None


def earlier_outputs(args) -> list[Path]:
    """The files of an earlier run that this run would write again: its bag, keepers'
    checkpoints, the children's logs."""
    found = [f for f in bag_files(args.record) if f.is_file()] if args.record else []
    found += sorted((args.out / "checkpoints").glob("keeper_*.npz"))
    found += sorted((args.out / "logs").glob("*.log"))
    return found


def prepare_out(args) -> None:
    """With --force, delete what an earlier run left where this one writes (a restarted keeper
    must never resume from an earlier run's checkpoint; the recorder never replaces a bag)."""
    if not args.force:
        return
    for f in earlier_outputs(args):
        f.unlink(missing_ok=True)
    if args.record:
        from transfer_tools.bag.layout import is_bag_dir_name
        bag = Path(args.record)
        if is_bag_dir_name(bag) and bag.is_dir() and not any(bag.iterdir()):
            bag.rmdir()


def child_parsers() -> dict[str, object]:
    """module -> its parse_args (imported here: bringup's --help stays fast)."""
    from keeper_agents.ros import keeper_node
    from keepaway_sim.ros import simulator_node
    from transfer_tools.ros import recorder_node
    return {"keepaway_sim.ros.simulator_node": simulator_node.parse_args,
            "keeper_agents.ros.keeper_node": keeper_node.parse_args,
            "transfer_tools.ros.recorder_node": recorder_node.parse_args}


def check_children(args) -> str | None:
    """The first child whose command line its own parser refuses: "name: reason", else None."""
    sim, keepers, recorder = make_children(args)
    parsers = child_parsers()
    # the keepers differ only in their agent: checking one checks the representation for all
    for child in (sim, keepers[0], *([recorder] if recorder else [])):
        err = io.StringIO()
        try:
            with contextlib.redirect_stderr(err):
                parsers[child.module](child.args)
        except SystemExit as e:
            if e.code:
                lines = err.getvalue().strip().splitlines() or [f"exit {e.code}"]
                reason = re.sub(r"^\S+: error: ", "", lines[-1])
                return f"{child.name}: {reason}"
    return None


def make_children(args, recorder_drain_s: float = 0.0
                  ) -> tuple[Child, list[Child], Child | None]:
    """The simulator, keepers and recorder of a run (not started). `recorder_drain_s`: how
    long a stopped recorder keeps recording while publishers remain: bringup stops it after
    every other node has exited and flushed (0: nothing to wait for, and a killed keeper's stale
    writer must not hold it); the launch stops every node at once and passes more."""
    out, logs = args.out, args.out / "logs"
    common = ["--task", args.task, "--region-size", str(args.region_size)]
    sim = Child("simulator", "keepaway_sim.ros.simulator_node", [
        *common, "--seed", str(args.seed), "--mode", args.mode, "--episodes", str(args.episodes),
        "--hours", str(args.hours), "--noise" if args.noise else "--no-noise",
        "--decision-timeout", str(args.decision_timeout), "--json",
        "--silent-timeout", str(args.silent_timeout),
        "--min-subscribers", "2" if args.record else "1",
        *(["--wait-recorder"] if args.record else [])], logs / "simulator.log",
        pipe_stdout=True)
    keepers = []
    for k in range(args.task_config.n_keepers):
        agent = f"keeper_{k}"
        kargs = [*common, "--agent", agent, "--seed", str(args.seed), "--min-subscribers",
                 "2" if args.record else "1",
                 "--checkpoint-out", str(out / "checkpoints" / f"{agent}.npz"),
                 "--checkpoint-every", str(args.checkpoint_every),
                 *(["--force"] if args.force else [])]
        kargs += ["--policy", args.policy] if args.policy else \
            ["--representation", args.representation, "--params", args.params]
        keepers.append(Child(agent, "keeper_agents.ros.keeper_node", kargs, logs / f"{agent}.log"))
    recorder = None
    if args.record:
        recorder = Child("recorder", "transfer_tools.ros.recorder_node",
                         ["--output", args.record, "--task", args.task,
                          "--drain-timeout", str(recorder_drain_s)], logs / "recorder.log")
    return sim, keepers, recorder


class SimEvents:
    """Collects the simulator's --json lines (episode events, the end summary) on a thread."""

    def __init__(self, stream):
        self.episodes: list[dict] = []
        self.end: dict | None = None
        self._thread = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._thread.start()

    def _read(self, stream) -> None:
        for line in stream:
            try:
                event = json.loads(line)
            except ValueError:
                continue
            if event.get("event") == "episode":
                self.episodes.append(event)
            elif event.get("event") == "end":
                self.end = event

    def join(self, timeout_s: float) -> None:
        self._thread.join(timeout_s)


class Progress(SimEvents):
    """The simulator's events, with live progress printed from them."""

    def __init__(self, stream, every_s: float):
        self.every_s = every_s
        self._last = (time.monotonic(), 0)
        super().__init__(stream)

    def maybe_print(self) -> None:
        now = time.monotonic()
        t, cycles0 = self._last
        if now - t < self.every_s or not self.episodes:
            return
        last = self.episodes[-1]
        recent = [e["duration_cycles"] for e in self.episodes[-50:]]
        rate = (last["total_cycles"] - cycles0) / (now - t)
        hours = last["total_cycles"] / CYCLES_PER_HOUR
        print(f"episode {last['episode'] + 1:6d} | sim {hours:6.3f} h | "
              f"mean hold (last {len(recent)}) {0.1 * sum(recent) / len(recent):5.2f} s | "
              f"{rate:6.0f} cycles/s", flush=True)
        self._last = (now, last["total_cycles"])


def hold_trend(durations: list[int], blocks: int = 5) -> list[float]:
    """Mean hold time (s) of each of `blocks` consecutive slices of the episodes."""
    n = len(durations)
    if n < blocks:
        return [0.1 * sum(durations) / n] if n else []
    edges = [round(i * n / blocks) for i in range(blocks + 1)]
    return [0.1 * sum(durations[a:b]) / (b - a) for a, b in zip(edges, edges[1:])]


def bag_topics(path: str) -> dict[str, tuple[str, int]]:
    """Topic -> (type, message count) of a finished bag."""
    from transfer_tools.bag import BagReader
    return {t: (i.type_name, i.message_count) for t, i in BagReader(path).topics.items()}


def run(args) -> dict:
    """Start everything, supervise until the run ends or a signal; stop in order; summarize."""
    prepare_out(args)
    sim, keepers, recorder = make_children(args)
    stop: list[int] = []  # the stop signals received
    for sig in STOP_SIGNALS:
        signal.signal(sig, lambda signum, _: stop.append(signum))
    end_with_ros2_parent(signal.SIGTERM)  # under the real `ros2 run`, which forwards no SIGTERM
    died: list[str] = []
    logs = ChildLogs()
    if recorder:
        logs.start(recorder)
    for child in keepers:
        logs.start(child)
    logs.start(sim)
    print(f"bringup: {args.task} {args.mode}, simulator pid {sim.pid}, keepers "
          + ", ".join(f"{c.name} pid {c.pid}" for c in keepers)
          + (f", recorder pid {recorder.pid} -> {args.record}" if recorder else ""), flush=True)
    progress = Progress(sim.proc.stdout, args.progress_every)
    try:
        while not stop and sim.running():
            time.sleep(0.2)
            progress.maybe_print()
            for child in keepers:
                if not child.running() and not child.given_up:
                    died.append(f"{child.name} (pid {child.pid}) exited with "
                                f"{child.proc.returncode}")
                    print(f"bringup: {died[-1]}", flush=True)
                    report_fatal(child, logs)
                    restart(child, args, logs)
            if recorder and not recorder.running() and not recorder.given_up:
                died.append(f"recorder (pid {recorder.pid}) exited with "
                            f"{recorder.proc.returncode}")
                print(f"bringup: {died[-1]}; recording stopped", flush=True)
                report_fatal(recorder, logs)
                recorder.given_up = True
            if all(c.given_up for c in keepers):
                died.append("every keeper was given up")
                print("bringup: no keeper left to play; stopping", flush=True)
                break
    finally:
        sim_rc = sim.stop(15.0)
        progress.join(5.0)
        keeper_rcs = [c.stop(20.0) for c in keepers]
        rec_rc = recorder.stop(20.0) if recorder else None
    if sim_rc not in (0, None) and not stop:
        died.append(f"simulator (pid {sim.pid}) exited with {sim_rc}")
        report_fatal(sim, logs)
    summary = summarize(args, progress, died, keeper_rcs, rec_rc, keepers, bool(stop))
    summary["signal"] = signal.Signals(stop[0]).name if stop else None
    return summary


class ChildLogs:
    """Where each start of a child begins in its (appended) log, and its last fatal lines."""

    FATAL = re.compile(r"\[(ERROR|FATAL)\]|\berror\b|^\w*(Error|Exception)\b|^Fatal",
                       re.IGNORECASE)

    def __init__(self):
        self.offsets: dict[str, int] = {}
        self.fatal: dict[str, list[str | None]] = {}  # name -> fatal line of each failure

    def start(self, child: Child) -> None:
        self.offsets[child.name] = child.log.stat().st_size if child.log.is_file() else 0
        child.start()

    def this_run(self, child: Child) -> str:
        """The log text written since the child's latest start."""
        try:
            with open(child.log, "rb") as f:
                f.seek(self.offsets.get(child.name, 0))
                return f.read().decode(errors="replace")
        except OSError:
            return ""

    def fatal_line(self, child: Child) -> str | None:
        """The last error line the child logged since its latest start (None: none)."""
        lines = [ln.strip() for ln in self.this_run(child).splitlines() if ln.strip()]
        for line in reversed(lines):
            if self.FATAL.search(line):
                return line
        return None


def report_fatal(child: Child, logs: ChildLogs) -> None:
    """Show a dead child's last error line on bringup's console (and remember it)."""
    line = logs.fatal_line(child)
    logs.fatal.setdefault(child.name, []).append(line)
    if line:
        print(f"bringup: {child.name}: {line} (log: {child.log})", flush=True)


def failed_at_start_up(child: Child, logs: ChildLogs) -> bool:
    """It died before it joined the game (the keeper logs 'acting with' once it has)."""
    return "acting with" not in logs.this_run(child)


def restart(child: Child, args, logs: ChildLogs) -> None:
    """Restart a crashed keeper (from its checkpoint file if one exists) while restarts last;
    one that failed at start-up the same way as the last time is not restarted again."""
    if child.restarts >= args.restarts:
        child.given_up = True
        print(f"bringup: {child.name} not restarted (--restarts {args.restarts} used up)",
              flush=True)
        return
    fatal = logs.fatal.get(child.name, [])
    if failed_at_start_up(child, logs) and len(fatal) >= 2 and fatal[-1] == fatal[-2]:
        child.given_up = True
        print(f"bringup: {child.name} not restarted: it failed at start-up the same way twice",
              flush=True)
        return
    ckpt = Path(child.args[child.args.index("--checkpoint-out") + 1])
    if ckpt.is_file() and "--checkpoint" not in child.args:
        child.args += ["--checkpoint", str(ckpt)]
    child.restarts += 1
    logs.start(child)
    print(f"bringup: restarted {child.name} (pid {child.pid}, restart {child.restarts})",
          flush=True)


def summarize(args, progress, died, keeper_rcs, rec_rc, keepers, interrupted) -> dict:
    end = progress.end or {}
    durations = end.get("durations") or [e["duration_cycles"] for e in progress.episodes]
    out = {"episodes": len(durations), "total_cycles": end.get("total_cycles"),
           "cycles_per_s": end.get("cycles_per_s"), "x_real_time": end.get("x_real_time"),
           "hold_trend_s": hold_trend(durations), "defaulted": end.get("defaulted"),
           "received": end.get("received"), "died": died, "interrupted": interrupted,
           "restarts": {c.name: c.restarts for c in keepers}, "out": str(args.out),
           "unacknowledged": end.get("unacknowledged") or [],
           "bag": args.record, "durations": durations}
    if args.record and rec_rc == 0:
        out["topics"] = bag_topics(args.record)
        out["bag_incomplete"] = bag_shortfall(out)
    return out


def bag_shortfall(s: dict) -> list[str]:
    """What the bag lacks compared with the simulator's own counts (empty: complete): every
    state of every cycle and episode end, every episode summary, every decision received."""
    topics, missing = s["topics"], []
    if s["total_cycles"] is None:
        return missing

    def short(topic: str, want: int) -> None:
        have = topics.get(topic, ("", 0))[1]
        if have < want:
            missing.append(f"{topic}: {have} of {want} messages")

    for agent, received in (s["received"] or {}).items():
        short(f"/keepaway/{agent}/state", s["total_cycles"] + s["episodes"])
        short(f"/keepaway/{agent}/decision", received)
    short("/keepaway/episodes", s["episodes"])
    return missing


def print_summary(s: dict) -> None:
    print(f"\nbringup: {s['episodes']} episodes, {s['total_cycles']} cycles"
          + (f", {s['cycles_per_s']:.0f} cycles/s ({s['x_real_time']:.0f}x real time)"
             if s.get("cycles_per_s") else ""))
    print("hold time trend (s, by fifths of the run): "
          + " -> ".join(f"{h:.2f}" for h in s["hold_trend_s"]))
    print(f"decisions received {s['received']}, defaulted {s['defaulted']}")
    for line in s["died"]:
        print(f"died: {line}")
    if s.get("unacknowledged"):
        print("not acknowledged by every reader at the end: " + ", ".join(s["unacknowledged"]))
    print(f"run directory: {s['out']}")
    if s.get("bag"):
        print(f"bag: {s['bag']}")
        for topic, (type_name, count) in sorted(s.get("topics", {}).items()):
            print(f"  {topic:34s} {type_name:38s} {count:8d}")
        for line in s.get("bag_incomplete", []):
            print(f"bag incomplete: {line}")


def main(argv: list[str] | None = None, prog: str = "bringup") -> int:
    """Entry point: run, print the summary; 1 if a process died, 128 + N if stopped by signal N
    (130 for Ctrl-C)."""
    args = parse_args(argv, prog)
    summary = run(args)
    try:
        if args.json:
            print(json.dumps(summary), flush=True)
        else:
            print_summary(summary)
    except OSError:  # the terminal went away (SIGHUP) or nobody reads: the run is saved anyway
        pass
    if summary["died"] or summary.get("bag_incomplete"):
        return 1
    return 128 + signal.Signals[summary["signal"]] if summary["interrupted"] else 0


if __name__ == "__main__":
    sys.exit(main())
