"""The UT takers at a held ball under server19: reproduce a frozen game and count freezes.

Usage: python benchmarks/held_ball_freeze.py trace [--seed 0] [--game 10] [--cycles 12]
           [--int-commands] [--localisation]
       python benchmarks/held_ball_freeze.py scan [--seeds 0 1 2] [--episodes 60]
           [--policy always_hold] [--int-commands] [--localisation]
Both use server19, perception "server" and KeepawayParams.taker_rush_held_ball False (the UT
takers as they are). ``trace`` plays game ``--game`` of BatchedGames(seed) (the per-cycle API
with game seed (seed, game), bit-identical) until an episode passes 300 cycles and prints, for
``--cycles`` cycles, the truth and what each taker believes (itself, the ball, the holder) and
sends. ``scan`` runs 16 games per seed until each has ``--episodes`` episodes or an episode
passes 3,000 cycles (a frozen game) and prints episodes played, the longest episode and the
frozen games. --int-commands: KeepawayParams.ut_int_commands; --localisation: wm_localisation.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from keepaway_sim import BatchedGames, KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim.cycle import unpack_world
from keepaway_sim.physics import DEG

FROZEN = 3000  # cycles: an episode this long counts as a frozen game
NAMES = {0: "none", 1: "dash", 2: "turn", 3: "kick"}


def behaviour(args) -> KeepawayParams:
    return KeepawayParams(perception="server", taker_rush_held_ball=False,
                          ut_int_commands=args.int_commands, wm_localisation=args.localisation)


def trace(args) -> int:
    task = TaskConfig(3, 2, 20.0, "server19")
    game = KeepawayGame(task, seed=(args.seed, args.game), behaviour=behaviour(args))
    n, m = 3, 2
    (pos, vel, body, wpos, wvel, wbody, _, _, carg1, _, _, _, _, ctype,
     _) = unpack_world(game._fw, game._iw, n, m)
    episodes = 0
    while game.cycle <= 300:
        if game.total_cycles > 20 * FROZEN:
            print(f"trace: no episode beyond 300 cycles in {game.total_cycles} cycles")
            return 1
        r = game.step({k: 0 for k in game.deciding_keepers()})
        if r.done:
            episodes += 1
            game.reset()
    print(f"game ({args.seed}, {args.game}): episode {episodes} passes 300 cycles "
          f"(cycle {game.cycle})")
    for _ in range(args.cycles):
        game.step({k: 0 for k in game.deciding_keepers()})
        d = np.hypot(*(pos[:5] - pos[5]).T)
        print(f"cycle {game.cycle}: ball ({pos[5, 0]:.3f}, {pos[5, 1]:.3f}) "
              f"|v| {np.hypot(*vel[5]):.4f}; " + "; ".join(
                  f"{'K' if i < n else 'T'}{i} ({pos[i, 0]:.2f}, {pos[i, 1]:.2f}) "
                  f"body {body[i] / DEG:.1f} d_ball {d[i]:.2f} sent {NAMES[int(ctype[i])]} "
                  f"{carg1[i]:.2f}" for i in range(n + m)))
        for j in range(n, n + m):
            print(f"  T{j} believes: itself ({wpos[j, j, 0]:.2f}, {wpos[j, j, 1]:.2f}) body "
                  f"{wbody[j, j] / DEG:.0f} v ({wvel[j, j, 0]:.2f}, {wvel[j, j, 1]:.2f}); ball "
                  f"({wpos[j, 5, 0]:.2f}, {wpos[j, 5, 1]:.2f}) v ({wvel[j, 5, 0]:.2f}, "
                  f"{wvel[j, 5, 1]:.2f}); K0 ({wpos[j, 0, 0]:.2f}, {wpos[j, 0, 1]:.2f})")
    return 0


def scan(args) -> int:
    task = TaskConfig(3, 2, 20.0, "server19")
    for seed in args.seeds:
        t0 = time.perf_counter()
        games = BatchedGames(task, 16, seed=seed, behaviour=behaviour(args))
        done = np.zeros(16, dtype=np.int64)
        longest = 0
        frozen: dict[int, int] = {}
        while True:
            rec = games.run(args.policy, 200)
            for g, c in zip(rec.game, rec.cycles):
                done[g] += 1
                longest = max(longest, int(c))
            cur = games.cycles
            for g in np.nonzero(cur > FROZEN)[0]:
                frozen.setdefault(int(g), int(done[g]))
            if all(done[g] >= args.episodes or g in frozen for g in range(16)):
                break
        longest = max(longest, int(games.cycles.max()))
        print(f"seed {seed}: {int(done.sum())} episodes ({args.policy}), longest "
              f"{0.1 * longest:.1f} s, frozen games (game: episodes before) "
              f"{frozen or 'none'} ({time.perf_counter() - t0:.0f} s)", flush=True)
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    for name in ("trace", "scan"):
        s = sub.add_parser(name)
        s.add_argument("--int-commands", action="store_true")
        s.add_argument("--localisation", action="store_true")
    t = sub.choices["trace"]
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--game", type=int, default=10)
    t.add_argument("--cycles", type=int, default=12)
    s = sub.choices["scan"]
    s.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    s.add_argument("--episodes", type=int, default=60)
    s.add_argument("--policy", default="always_hold")
    args = p.parse_args(argv)
    if args.cmd == "scan" and args.episodes < 1:
        print(f"held_ball_freeze: error: --episodes must be >= 1, got {args.episodes}",
              file=sys.stderr)
        return 2
    return trace(args) if args.cmd == "trace" else scan(args)


if __name__ == "__main__":
    sys.exit(main())
