"""How often and how far the players' effort falls with the server's stamina model on.

Usage: python benchmarks/stamina_effort.py [--seed 0] [--episodes 600] [--inc 45]
                                            [--policy hand_coded]
Plays 3v2 20 m episodes (server19, perception "server", the UT takers, ServerParams.stamina on
with stamina_inc_max INC) through the per-cycle API in 16 games seeded (seed, b), the first
ceil(N/16) episodes of each (as run_episodes, so the hold times are those of
benchmarks/fidelity.py's row), and prints per role (keepers, takers): the share of player-cycles
with effort below 1, the lowest effort, the mean effort of those cycles, the share of episodes in
which some player's effort fell below 1, and the hold-time mean / median / ball out.
An episode beyond 3,000 cycles (a frozen game of the UT takers) is cut and counted.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim.curve_stats import sample_mean_ci
from keepaway_sim.params import physics_preset
from keepaway_sim.policies import make_policy

MAX_CYCLES = 3000
N_GAMES = 16


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--episodes", type=int, default=600)
    p.add_argument("--inc", type=float, default=45.0, help="stamina_inc_max")
    p.add_argument("--policy", default="hand_coded",
                   choices=["hand_coded", "always_hold", "random"])
    args = p.parse_args(argv)
    if args.episodes < 2 or not (np.isfinite(args.inc) and args.inc >= 0):
        print("stamina_effort: error: --episodes must be >= 2 and --inc finite >= 0",
              file=sys.stderr)
        return 2
    n, m = 3, 2
    task = TaskConfig(n, m, 20.0, "server19")
    server = dataclasses.replace(physics_preset("server19"), stamina=True,
                                 stamina_inc_max=args.inc)
    beh = KeepawayParams(perception="server", taker_rush_held_ball=False)
    per = -(-args.episodes // N_GAMES)
    lens, outs = [[] for _ in range(N_GAMES)], [[] for _ in range(N_GAMES)]
    low = {"keepers": 0, "takers": 0}
    cycles = {"keepers": 0, "takers": 0}
    low_sum = {"keepers": 0.0, "takers": 0.0}
    lowest = {"keepers": 1.0, "takers": 1.0}
    ep_low = {"keepers": [[] for _ in range(N_GAMES)], "takers": [[] for _ in range(N_GAMES)]}
    cut = 0
    for b in range(N_GAMES):
        game = KeepawayGame(task, params=server, seed=(args.seed, b), behaviour=beh)
        policy = make_policy(args.policy, task, seed=(args.seed, b, 1))
        tired = {"keepers": False, "takers": False}
        while len(lens[b]) < per:
            acts = {k: policy(game.state(k)) for k in game.deciding_keepers()}
            r = game.step(acts)
            for j in range(n + m):
                role = "keepers" if j < n else "takers"
                e = game.stamina(j)["effort"]
                cycles[role] += 1
                if e < 1.0:
                    low[role] += 1
                    low_sum[role] += e
                    lowest[role] = min(lowest[role], e)
                    tired[role] = True
            if r.done or game.cycle > MAX_CYCLES:
                cut += not r.done
                lens[b].append(game.cycle)
                outs[b].append(r.end_reason == "ball_out")
                for role in tired:
                    ep_low[role][b].append(tired[role])
                    tired[role] = False
                game.reset()
    order = [(e, g) for e in range(per) for g in range(N_GAMES)][:args.episodes]
    s = 0.1 * np.array([lens[g][e] for e, g in order], dtype=float)
    out = np.array([outs[g][e] for e, g in order])
    mean, half, _ = sample_mean_ci(s)
    print(f"seed {args.seed}, {args.policy}, stamina_inc_max {args.inc:g}: {len(s)} episodes "
          f"({cut} cut at {MAX_CYCLES} cycles): mean {mean:.2f} [{mean - half:.2f}, "
          f"{mean + half:.2f}] s, median {np.median(s):.2f} s, ball out {100 * out.mean():.1f} %")
    for role in ("keepers", "takers"):
        eps = np.array([ep_low[role][g][e] for e, g in order])
        share = low[role] / max(cycles[role], 1)
        mean_low = low_sum[role] / low[role] if low[role] else float("nan")
        print(f"  {role}: effort < 1 in {100 * share:.2f} % of player-cycles "
              f"({low[role]} of {cycles[role]}), lowest {lowest[role]:.3f}, mean when < 1 "
              f"{mean_low:.3f}; episodes with some {role[:-1]} below 1: {100 * eps.mean():.1f} %"
              + (f" (their mean hold {s[eps].mean():.2f} s)" if eps.any() else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
