"""Fidelity: this simulator beside the real soccer server (issue 11's calibration numbers).

Usage: python benchmarks/fidelity.py [--episodes 2000] [--seed 0] [--perception server]
                                   [--ut-takers] [--int-commands] [--fastest-with-takers]
                                   [--say-hear] [--stamina 45] [--reset-body]
                                   [--reset-episode] [--policy hand_coded]
                                   [--no-v9] [--no-ablation]
                                   [--write docs/benchmarks.md]
Prints three markdown tables: (1) the `server19` preset beside rcssserver 19.0.0 running the UT
Keepaway players (3v2, 20 m; real-server figures from issue 11), with the targets (mean within
10 %, ball-out share within 8 percentage points); (2) the `v9` preset (the default) on the
tasks of the paper's era beside this simulator's figures before issue 11; (3) an ablation: each
fidelity mechanism switched off in turn under `server19`. --write replaces the section between
the fidelity markers in the given markdown file (machine and date included).

Episodes come from the batched kernel (keepaway_sim.run_episodes: 16 games seeded (seed, b),
the first episodes of each game, so short episodes are not favoured). --perception chooses the
players' world models for every row (default: KeepawayParams' default); the ablation's
"perception" rows switch it from there.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import os
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from keepaway_sim import KeepawayParams, ServerParams, TaskConfig, run_episodes
from keepaway_sim import layout as L
from keepaway_sim.curve_stats import sample_mean_ci
from keepaway_sim.params import physics_preset


@dataclass(frozen=True)
class Reference:
    """One real-server row of issue 11 (rcssserver 19.0.0 defaults, synch mode, UT players)."""

    policy: str
    episodes: int
    mean_s: float
    sem_s: float
    median_s: float
    ball_out_pct: float


REAL_SERVER19 = [Reference("random", 446, 5.14, 0.09, 5.0, 26.5),
                 Reference("always_hold", 696, 3.04, 0.05, 2.7, 44.8),
                 Reference("hand_coded", 570, 12.60, 0.38, 10.45, 51.4)]

# (task, region, policy) -> (mean s, ball out %) of this simulator before issue 11 (issue 11)
V9_ROWS = [("3v2", 20.0, "random"), ("3v2", 20.0, "always_hold"), ("3v2", 20.0, "hand_coded"),
           ("4v3", 20.0, "hand_coded"), ("4v3", 25.0, "hand_coded"), ("5v4", 20.0, "hand_coded")]
BEFORE = {("3v2", 20.0, "random"): (4.31, 6.9), ("3v2", 20.0, "always_hold"): (2.37, 27.2),
          ("3v2", 20.0, "hand_coded"): (10.67, 33.9), ("4v3", 20.0, "hand_coded"): (3.77, None),
          ("4v3", 25.0, "hand_coded"): (4.81, None)}

MEAN_TOL = 0.10  # issue 11's targets
OUT_TOL_PP = 8.0


@dataclass(frozen=True)
class Switch:
    """A fidelity mechanism and the parameter overrides that switch it off."""

    name: str
    off: str
    """what the simulator does with the mechanism off"""
    server: dict = field(default_factory=dict)
    """ServerParams overrides (on top of the preset)"""
    keepaway: dict = field(default_factory=dict)
    """KeepawayParams overrides"""


# Each mechanism of issue 11, off in turn. Adding a mechanism is one line here.
ABLATIONS = [
    Switch("kick noise (v12+)", "no kick noise (kick_rand 0)", server={"kick_rand": 0.0}),
    Switch("polar movement noise", "per-axis uniform noise (pre-12)",
           server={"movement_noise": "axis"}),
    Switch("dash power >= 0", "negative dashes reach the physics (min_dash_power -100)",
           server={"min_dash_power": -100.0}),
    Switch("server-19 speed limits", "v9 limits (ball 2.7, player 1.2 m/cycle)",
           server={"ball_speed_max": 2.7, "player_speed_max": 1.2}),
    Switch("collisions", "no collisions", server={"collisions": False}),
    Switch("keepaway referee", "simplified referee (reset on no taker, same-cycle turnover, "
           "3-corner rotation)", keepaway={"server_referee": False}),
    Switch("perception: quantisation", "see timing and UT prediction, unquantised",
           keepaway={"perception": "exact"}),
    Switch("perception (world models)", "every player acts on the true state",
           keepaway={"perception": "full"}),
    Switch("world models: collision detection", "a collision goes unnoticed until the next see",
           keepaway={"wm_collision": False}),
    # no row for wm_localisation (the UT particle filter over the flags): off by default for
    # its cost; measured on, with perception "server", in docs/benchmarks.md
    Switch("UT pass (kickTo)", "simplified pass kick", keepaway={"ut_pass": False}),
    Switch("UT holdBall", "simplified hold", keepaway={"ut_hold": False}),
    Switch("UT moveToPos (7 deg, negative dashes)", "simplified movement",
           keepaway={"ut_move": False}),
    Switch("UT interception", "steady-speed interception", keepaway={"ut_intercept": False}),
    Switch("UT interceptClose", "predictCommandToInterceptBall's move only",
           keepaway={"ut_intercept_close": False}),
    # no row for taker_rush_held_ball off (the UT takers): under server19 it can freeze a game
    # for good, and run_episodes would never return (KeepawayParams.taker_rush_held_ball)
    Switch("UT pass follow-through", "simplified follow-through",
           keepaway={"ut_follow_through": False}),
    Switch("UT takers (marking)", "simplified marking", keepaway={"ut_takers": False}),
]


@dataclass(frozen=True)
class Stats:
    """Hold-time statistics of one row."""

    episodes: int
    mean: float
    ci95: float
    median: float
    p10: float
    p90: float
    out_pct: float
    longest: float
    """the longest episode (s): a game the takers freeze shows here first"""

    @classmethod
    def of(cls, cycles: np.ndarray, reasons: np.ndarray) -> "Stats":
        s = 0.1 * np.asarray(cycles, dtype=float)
        n = s.shape[0]
        mean, half, _ = sample_mean_ci(s)
        return cls(n, mean, half, float(np.median(s)), float(np.percentile(s, 10)),
                   float(np.percentile(s, 90)), 100.0 * float(np.mean(reasons == L.END_BALL_OUT)),
                   float(s.max()))


BASE = {"perception": KeepawayParams().perception}
"""KeepawayParams overrides of every row (main's --perception)."""

SERVER: dict = {}
"""ServerParams overrides of every row on top of the preset (main's --stamina)."""


def measure(task: TaskConfig, policy: str, episodes: int, seed: int,
            switch: Switch | None = None) -> Stats:
    """Play ``episodes`` of ``policy`` under the task's preset with ``switch`` off."""
    server = dataclasses.replace(physics_preset(task.physics), **SERVER)
    keepaway = KeepawayParams(**BASE)
    if switch is not None:
        server = dataclasses.replace(server, **switch.server)
        keepaway = dataclasses.replace(keepaway, **switch.keepaway)
    rec = run_episodes(task, policy, episodes, seed=seed, params=server, behaviour=keepaway)
    return Stats.of(rec.cycles, rec.end_reason)


def fmt(s: Stats) -> str:
    return (f"{s.mean:.2f} [{s.mean - s.ci95:.2f}, {s.mean + s.ci95:.2f}] | {s.median:.2f} | "
            f"{s.p10:.1f} / {s.p90:.1f} | {s.out_pct:.1f} %")


def server19_table(episodes: int, seed: int,
                   policy: str | None = None) -> tuple[list[str], dict[str, Stats]]:
    task = TaskConfig(3, 2, 20.0, "server19")
    lines = ["| policy | ours: mean [95% CI] (s) | median | p10 / p90 | ball out | real server: "
             "mean +- s.e.m. (episodes) | median | ball out | mean off by | ball out off by |"
             " targets |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    full = {}
    for ref in REAL_SERVER19:
        if policy is not None and ref.policy != policy:
            continue
        s = measure(task, ref.policy, episodes, seed)
        full[ref.policy] = s
        dm = (s.mean - ref.mean_s) / ref.mean_s
        dout = s.out_pct - ref.ball_out_pct
        ok = "met" if abs(dm) <= MEAN_TOL and abs(dout) <= OUT_TOL_PP else "NOT met"
        lines.append(f"| {ref.policy} | {fmt(s)} | {ref.mean_s:.2f} +- {ref.sem_s:.2f} "
                     f"({ref.episodes}) | {ref.median_s:.2f} | {ref.ball_out_pct:.1f} % | "
                     f"{100 * dm:+.1f} % | {dout:+.1f} pp | {ok} |")
    return lines, full


def v9_table(episodes: int, seed: int) -> list[str]:
    lines = ["| task | region | policy | mean [95% CI] (s) | median | p10 / p90 | ball out | "
             "before issue 11: mean, ball out |", "|---|---|---|---|---|---|---|---|"]
    for name, region, policy in V9_ROWS:
        task = TaskConfig.from_name(name, region, "v9")
        s = measure(task, policy, episodes, seed)
        before = BEFORE.get((name, region, policy))
        b = "" if before is None else f"{before[0]:.2f} s" + (
            "" if before[1] is None else f", {before[1]:.1f} %")
        lines.append(f"| {name} | {region:g} m | {policy} | {fmt(s)} | {b} |")
    return lines


def ablation_table(episodes: int, seed: int, full: dict[str, Stats]) -> list[str]:
    task = TaskConfig(3, 2, 20.0, "server19")
    pols = [r.policy for r in REAL_SERVER19]
    head = " | ".join(f"{p}: mean (s), ball out" for p in pols)
    lines = [f"| mechanism off | what the simulator does instead | {head} |",
             "|---|---|" + "---|" * len(pols),
             "| (none: server19 as above) | | " + " | ".join(
                 f"{full[p].mean:.2f}, {full[p].out_pct:.1f} %" for p in pols) + " |"]
    names = {f.name for f in dataclasses.fields(ServerParams)} | {
        f.name for f in dataclasses.fields(KeepawayParams)}
    for sw in ABLATIONS:
        if not set(sw.server) | set(sw.keepaway) <= names:
            lines.append(f"| {sw.name} | (switch not in this build) |" + " |" * len(pols))
            continue
        cells = []
        for p in pols:
            s = measure(task, p, episodes, seed, sw)
            cells.append(f"{s.mean:.2f} ({s.mean - full[p].mean:+.2f}), {s.out_pct:.1f} % "
                         f"({s.out_pct - full[p].out_pct:+.1f})")
        lines.append(f"| {sw.name} | {sw.off} | " + " | ".join(cells) + " |")
    return lines


START = "<!-- fidelity:start (benchmarks/fidelity.py --write) -->"
END = "<!-- fidelity:end -->"


def machine() -> str:
    mem = ""
    try:
        kb = int(next(x for x in open("/proc/meminfo") if x.startswith("MemTotal")).split()[1])
        mem = f", {kb / 2**20:.0f} GiB"
    except (OSError, StopIteration, ValueError):
        pass
    return (f"{os.cpu_count()} cores ({platform.processor() or platform.machine()}){mem}, "
            f"{platform.platform()}, Python {platform.python_version()}")


def write_section(path: Path, body: str) -> None:
    """Replace the fidelity section of ``path`` (or append it) via a temporary file."""
    text = path.read_text() if path.exists() else ""
    block = f"{START}\n{body}\n{END}"
    if START in text and END in text:
        text = text[:text.index(START)] + block + text[text.index(END) + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)


SWITCH_FLAGS = [
    ("--ut-takers", "taker_rush_held_ball", False, False,
     "the UT takers intercept a held ball; can freeze a game under server19"),
    ("--int-commands", "ut_int_commands", True, False,
     "the UT players' whole-number command arguments"),
    ("--fastest-with-takers", "ut_fastest_with_takers", True, False,
     "the takers counted in the keepers' fastest-to-ball, createInterceptFeatures"),
    ("--say-hear", "ut_say_hear", True, True,
     "the UT players' say / hear messages: the ball's BallInfo; needs --perception server/exact"),
    ("--reset-body", "reset_keeps_body", True, False,
     "the reset leaves the body angles, as the server's Player::place"),
    ("--reset-episode", "ut_reset_episode", True, True,
     "the UT world models forget at a reset; needs --perception server/exact"),
]
"""main's KeepawayParams flags: (flag, field, value in every row, needs world models, help)."""


def _dest(flag: str) -> str:
    return flag[2:].replace("-", "_")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=2000, help="episodes per row")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--perception", choices=list(L.PERCEPTION_MODES),
                   default=KeepawayParams().perception,
                   help="players' world models in every row (default %(default)s)")
    for flag, field_name, value, _, text in SWITCH_FLAGS:
        p.add_argument(flag, action="store_true",
                       help=f"every row with KeepawayParams.{field_name} {value} ({text})")
    p.add_argument("--stamina", type=float, metavar="INC",
                   help="every row with ServerParams.stamina True and stamina_inc_max INC (the "
                        "server's default 45; the Keepaway start script's 3500)")
    p.add_argument("--policy", choices=[r.policy for r in REAL_SERVER19],
                   help="only this row of the server19 table (with --ut-takers a frozen game "
                        "in another row cannot stall it); needs --no-ablation")
    p.add_argument("--no-v9", action="store_true", help="skip the v9 table")
    p.add_argument("--no-ablation", action="store_true")
    p.add_argument("--write", metavar="MARKDOWN", help="replace the fidelity section there")
    args = p.parse_args(argv)
    if args.episodes < 2:
        print(f"fidelity: error: --episodes must be >= 2, got {args.episodes}", file=sys.stderr)
        return 2
    for flag, _, _, world_models, _ in SWITCH_FLAGS:
        if world_models and getattr(args, _dest(flag)) and args.perception == "full":
            print(f"fidelity: error: {flag} needs --perception server or exact (with \"full\" "
                  "every player acts on the true state)", file=sys.stderr)
            return 2
    if args.policy and not args.no_ablation:
        print("fidelity: error: --policy needs --no-ablation (the ablation compares all three "
              "rows)", file=sys.stderr)
        return 2
    BASE["perception"] = args.perception
    for flag, field_name, value, _, _ in SWITCH_FLAGS:
        if getattr(args, _dest(flag)):
            BASE[field_name] = value
    if args.stamina is not None:
        if not (np.isfinite(args.stamina) and args.stamina >= 0):
            print(f"fidelity: error: --stamina must be a finite number >= 0, got "
                  f"{args.stamina}", file=sys.stderr)
            return 2
        SERVER.update(stamina=True, stamina_inc_max=args.stamina)
    t0 = time.perf_counter()
    out = []
    s19, full = server19_table(args.episodes, args.seed, args.policy)
    out += ["#### `server19` preset beside the real server (3v2, 20 m)", "", *s19, ""]
    print("\n".join(out), flush=True)
    print("longest episode: " + ", ".join(f"{k} {v.longest:.1f} s" for k, v in full.items()),
          flush=True)
    if not args.no_v9:
        v9 = ["#### `v9` preset (default)", "", *v9_table(args.episodes, args.seed), ""]
        print("\n".join(v9), flush=True)
        out += v9
    if not args.no_ablation:
        ab = ["#### Ablation under `server19` (3v2, 20 m): each mechanism off in turn "
              "(change against the full preset in brackets)", "",
              *ablation_table(args.episodes, args.seed, full), ""]
        print("\n".join(ab), flush=True)
        out += ab
    wall = time.perf_counter() - t0
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = (f"`python benchmarks/fidelity.py --episodes {args.episodes} --seed {args.seed} "
            f"--perception {args.perception}"
            f"{''.join(f' {f[0]}' for f in SWITCH_FLAGS if getattr(args, _dest(f[0])))}"
            f"{f' --stamina {args.stamina:g}' if args.stamina is not None else ''}"
            f"{f' --policy {args.policy}' if args.policy else ''}` "
            f"({stamp}, {machine()}; {wall:.0f} s wall). Means with 95% t intervals; p10 / p90 "
            f"the 10th / 90th percentiles; real-server figures from issue 11; targets: mean "
            f"within {100 * MEAN_TOL:.0f} %, ball-out share within {OUT_TOL_PP:.0f} pp.")
    print(head)
    if args.write:
        write_section(Path(args.write), head + "\n\n" + "\n".join(out).rstrip("\n"))
        print(f"wrote {args.write}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
