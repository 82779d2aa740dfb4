"""Nodes (issue 5): lockstep throughput with three cmac keeper processes, where the time goes per
cycle, the recording overhead, and the realtime mode's cycle lateness.

Every node is its own OS process, as with `bringup`. Run from the repository root:
    .venv/bin/python benchmarks/nodes_throughput.py [--hours 0.5] [--realtime-minutes 2]
Uses its own ROS_DOMAIN_ID and localhost discovery; prints Markdown for docs/benchmarks.md.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

STATS = re.compile(r"(keeper_\d): (\d+) states, (\d+) decisions, decide (\d+) us, publish "
                   r"decision\+experience (\d+) us")


def start(module: str, *args: str, log: Path, cwd: Path, pipe: bool = False,
          code: str | None = None) -> subprocess.Popen:
    """`python -m module` of this tree, or of the source tree `code` (PYTHONPATH), in the
    run's own folder cwd (what a node writes relative to it, e.g. periodic checkpoints, stays
    there; `-m` puts cwd first on sys.path, so cwd must not hold another tree's packages)."""
    env = None if code is None else {**os.environ, "PYTHONPATH": code}
    with open(log, "wb") as f:
        return subprocess.Popen([sys.executable, "-m", module, *args], stderr=f,
                                stdout=subprocess.PIPE if pipe else f, text=pipe or None,
                                env=env, cwd=cwd)


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        proc.wait(60)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def run(tmp: Path, sim_args: list[str], keeper_args: list[str], record: bool,
        code: str | None = None) -> dict:
    """One simulator run against three keeper processes (and the recorder); its figures.
    code: a source tree to run instead of this one (PYTHONPATH), e.g. the code before a change."""
    procs = []
    run_dir = tmp / f"run{time.monotonic_ns()}"  # a bag folder per run (metadata.yaml beside it)
    run_dir.mkdir()
    bag = run_dir / "run.mcap"
    try:
        if record:
            procs.append(start("transfer_tools.ros.recorder_node", "-o", str(bag),
                               log=tmp / "recorder.log", cwd=run_dir, code=code))
        for k in range(3):
            procs.append(start("keeper_agents.ros.keeper_node", "--agent", f"keeper_{k}",
                               "--no-save-on-exit", "--min-subscribers", "2" if record else "1",
                               *keeper_args, log=tmp / f"keeper_{k}.log", cwd=run_dir,
                               code=code))
        sim = start("keepaway_sim.ros.simulator_node", "--json", "--min-subscribers",
                    "2" if record else "1", *sim_args, log=tmp / "sim.log", cwd=run_dir, pipe=True,
                    code=code)
        lines: list[str] = []
        marks: list[tuple[int, float]] = []  # (total cycles, CPU s of every process) at events
        pids = [p.pid for p in procs] + [sim.pid]

        def read() -> None:
            for line in sim.stdout:
                lines.append(line)
                event = json.loads(line)
                if event.get("event") in ("episode", "end") and (
                        not marks or event["event"] == "end"):
                    marks.append((event["total_cycles"], _cpu_s(pids)))

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        while sim.poll() is None:  # a node that died would leave the simulator waiting for it
            dead = [p for p in procs if p.poll() is not None]
            if dead:
                sim.kill()
                log = Path(tmp) / ("recorder.log" if "recorder" in dead[0].args[2]
                                   else f"{dead[0].args[4]}.log")
                last = (log.read_text().strip().splitlines() or [""])[-1]
                raise RuntimeError(f"{dead[0].args[2]} exited with {dead[0].returncode} "
                                   f"during the run: {last}")
            time.sleep(0.5)
        reader.join()
        end = json.loads(lines[-1])
    finally:
        for p in procs:
            stop(p)
    # every process of the run from its first episode to its end (start-up and JIT compiles
    # excluded): robust to other load, unlike cycles/s
    (c0, s0), (c1, s1) = marks[0], marks[-1]
    end["cpu_ms_per_cycle"] = 1e3 * (s1 - s0) / max(c1 - c0, 1)
    keepers = {}
    for k in range(3):
        m = STATS.search((tmp / f"keeper_{k}.log").read_text())
        if m:
            keepers[m.group(1)] = dict(zip(("states", "decisions", "decide_us", "publish_us"),
                                           map(int, m.groups()[1:])))
    end["keepers"] = keepers
    return end


def _cpu_s(pids: list[int]) -> float:
    """User + system CPU seconds of the processes pids so far (from /proc)."""
    total = 0
    for pid in pids:
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        total += int(fields[11]) + int(fields[12])
    return total / os.sysconf("SC_CLK_TCK")


def in_process(hours: float) -> float:
    from keeper_agents.trainer import TrainConfig, train
    train(TrainConfig(representation="cmac", hours=0.02, seed=1))  # JIT compilation, not timed
    r = train(TrainConfig(representation="cmac", hours=hours, seed=0))
    return r.total_cycles / r.wall_s


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=0.5, help="simulated hours per lockstep run")
    ap.add_argument("--realtime-minutes", type=float, default=2.0, help="0: skip realtime")
    ap.add_argument("--repeats", type=int, default=1,
                    help="alternate runs without and with the recorder; medians reported")
    ap.add_argument("--baseline", metavar="DIR",
                    help="only compare: lockstep + recorder runs of the source tree DIR (e.g. "
                         "`git archive REV | tar -x -C DIR`) alternating with this tree's")
    args = ap.parse_args(argv)
    if args.baseline:
        return compare(args)
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 80))
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, load average {os.getloadavg()[0]:.1f}")
    lock = ["--mode", "lockstep", "--hours", str(args.hours), "--seed", "0"]
    keeper = ["--representation", "cmac", "--seed", "0"]
    with tempfile.TemporaryDirectory() as tmp:
        ips, plains, recs = [], [], []
        for _ in range(args.repeats):
            ips.append(in_process(args.hours))
            plains.append(run(Path(tmp), lock, keeper, record=False))
            recs.append(run(Path(tmp), lock, keeper, record=True))
        realtime = {}
        if args.realtime_minutes > 0:
            rt_hours = args.realtime_minutes / 60  # realtime: one simulated hour per wall hour
            realtime = run(Path(tmp), ["--mode", "realtime", "--hours", f"{rt_hours:.6f}",
                                       "--seed", "0", "--field-every", "1"], keeper,
                           record=False)
    rates = {"in-process trainer (no ROS, 1 process)": ips,
             "over ROS": [r["cycles_per_s"] for r in plains],
             "over ROS + recorder": [r["cycles_per_s"] for r in recs]}
    print("\n| lockstep 3v2, 3 cmac keeper processes | cycles/s (median) | x real time | runs |")
    print("|---|---|---|---|")
    for name, values in rates.items():
        med = float(np.median(values))
        print(f"| {name} | {med:.0f} | {med / 10:.0f} | "
              + ", ".join(f"{v:.0f}" for v in values) + " |")
    pairs = [1 - r["cycles_per_s"] / p["cycles_per_s"] for p, r in zip(plains, recs)]
    print("\nrecording overhead (per pair of consecutive runs): "
          + ", ".join(f"{100 * x:.0f}%" for x in pairs)
          + f"; median {100 * float(np.median(pairs)):.0f}% fewer cycles/s; defaulted: "
          + str([r["defaulted"] for r in plains + recs]))
    plain = sorted(plains, key=lambda r: r["cycles_per_s"])[len(plains) // 2]  # the median run
    u = plain["us_per_cycle"]
    print("\nsimulator, us per cycle: " + ", ".join(f"{k} {v:.0f}" for k, v in u.items()))
    for agent, k in plain["keepers"].items():
        print(f"{agent}: {k['states']} states, {k['decisions']} decisions, decide "
              f"{k['decide_us']} us, publish {k['publish_us']} us per decision")
    if not realtime:
        return 0
    lat = realtime.get("lateness_ms", {})
    print(f"\nrealtime ({args.realtime_minutes:g} min, {lat.get('cycles')} cycles, field markers "
          "every cycle): lateness ms " + ", ".join(f"{k} {v:.2f}" for k, v in lat.items()
                                                    if k not in ("cycles", "over_10ms"))
          + f"; cycles > 10 ms late: {lat.get('over_10ms')}; defaulted {realtime['defaulted']}")
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f}")
    return 0


def compare(args) -> int:
    """Before/after in one run: the baseline tree and this tree, alternating, recorder on."""
    os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 80))
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    here = str(Path(__file__).resolve().parents[1])
    print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, load average {os.getloadavg()[0]:.1f}; "
          f"baseline {args.baseline}, this tree {here}")
    lock = ["--mode", "lockstep", "--hours", str(args.hours), "--seed", "0"]
    keeper = ["--representation", "cmac", "--seed", "0"]
    rates: dict[str, list[float]] = {"baseline": [], "this tree": []}
    cpus: dict[str, list[float]] = {"baseline": [], "this tree": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            for name, code in (("baseline", args.baseline), ("this tree", here)):
                r = run(Path(tmp), lock, keeper, record=True, code=code)
                rates[name].append(r["cycles_per_s"])
                cpus[name].append(r["cpu_ms_per_cycle"])
                print(f"{name}: {r['cycles_per_s']:.0f} cycles/s, {r['cpu_ms_per_cycle']:.2f} "
                      f"CPU ms per cycle, defaulted {r['defaulted']}, load average "
                      f"{os.getloadavg()[0]:.1f}", flush=True)
    print("\n| lockstep 3v2, 3 cmac keepers + recorder | cycles/s (median) | runs | CPU ms per "
          "cycle, all processes (median) | runs |")
    print("|---|---|---|---|---|")
    for name, values in rates.items():
        print(f"| {name} | {float(np.median(values)):.0f} | "
              + ", ".join(f"{v:.0f}" for v in values)
              + f" | {float(np.median(cpus[name])):.2f} | "
              + ", ".join(f"{v:.2f}" for v in cpus[name]) + " |")
    ratio = [b / a for a, b in zip(rates["baseline"], rates["this tree"])]
    cratio = [b / a for a, b in zip(cpus["baseline"], cpus["this tree"])]
    print(f"\nthis tree / baseline per pair: cycles/s {', '.join(f'{x:.2f}' for x in ratio)} "
          f"(median {float(np.median(ratio)):.2f}); CPU per cycle "
          f"{', '.join(f'{x:.2f}' for x in cratio)} (median {float(np.median(cratio)):.2f}); "
          f"load average at the end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
