"""How often the UT keeperStateVars would differ from ours at the hand-coded keepers' decisions.

Usage: python benchmarks/hand_coded_reference.py [--seed 1] [--episodes 300]
Plays 3v2 hand-coded episodes (server19, perception "server", the UT takers) through the
per-cycle API and counts, over every decision (a keeper that can kick the ball in its own world
model): decisions where another keeper is closer to the ball in the decider's world model
(WorldModel::keeperStateVars takes that keeper, PB, as K1; ours the decider), of those the ones
where the hand-coded action from PB's view differs, and decisions with some player below
player_conf_thr 0.88 (sortClosestTo fails, keeperWithBall holds "clueless"). An episode beyond
3,000 cycles (a frozen game of the UT takers) is cut and counted.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from keepaway_sim import KeepawayGame, KeepawayParams, TaskConfig
from keepaway_sim.perception import PLAYER_CONF_THR
from keepaway_sim.policies import hand_coded_action
from keepaway_sim.state_vars import state_vector

MAX_CYCLES = 3000


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--episodes", type=int, default=300)
    args = p.parse_args(argv)
    if args.episodes < 1:
        print(f"hand_coded_reference: error: --episodes must be >= 1, got {args.episodes}",
              file=sys.stderr)
        return 2
    n, m = 3, 2
    task = TaskConfig(n, m, 20.0, "server19")
    beh = KeepawayParams(perception="server", taker_rush_held_ball=False)
    game = KeepawayGame(task, seed=args.seed, behaviour=beh)
    decisions = other = differ = low_conf = episodes = cut = 0
    while episodes < args.episodes:
        actions = {}
        for k in game.deciding_keepers():
            wm = game.world_model(k)
            pos = np.ascontiguousarray(wm["pos"])
            a = int(hand_coded_action(game.state(k), n, m))
            actions[k] = a
            decisions += 1
            low_conf += bool((wm["conf"][:n + m] < PLAYER_CONF_THR).any())
            pb = int(np.argmin(np.hypot(*(pos[:n] - pos[n + m]).T)))
            if pb != k:
                other += 1
                differ += int(hand_coded_action(state_vector(pos, pb, n, m), n, m)) != a
        game.step(actions)
        if game.done or game.cycle > MAX_CYCLES:
            cut += not game.done
            episodes += 1
            game.reset()
    print(f"seed {args.seed}: {episodes} episodes ({cut} cut at {MAX_CYCLES} cycles), "
          f"{decisions} decisions; another keeper closer to the ball in the decider's world "
          f"model: {other} ({100.0 * other / max(decisions, 1):.2f} %), hand-coded action "
          f"different from its view: {differ}; some player below confidence "
          f"{PLAYER_CONF_THR}: {low_conf}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
