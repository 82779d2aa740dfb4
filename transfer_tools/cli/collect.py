"""`ros2 run keepaway collect`: play a checkpoint or benchmark policy in-process, write experience.

The bag (a rosbag2 bag directory, or a bare .mcap) holds `/keepaway/<agent>/experience` in the
format the recorder writes; it appears under its name only when complete.
"""
from __future__ import annotations

import sys

from keeper_agents.representations import load_representation
from keepaway_sim import TaskConfig
from keepaway_sim.cli.args import SEED, Parser, add_force, number, task_name
from keepaway_sim.outputs import check_output_file
from keepaway_sim.policies import POLICIES
from transfer_tools.cli.common import run_cli
from transfer_tools.experience.table import write_experience
from transfer_tools.experience.collect import FixedPolicy, play


def parser() -> Parser:
    """The collect command line."""
    p = Parser(prog="collect", description=__doc__)
    who = p.add_mutually_exclusive_group(required=True)
    who.add_argument("--checkpoint", action="append", metavar="CKPT",
                     help="representation checkpoint (once: shared by all keepers; or one per "
                          "keeper, repeated)")
    who.add_argument("--policy", choices=sorted(POLICIES), help="benchmark policy instead")
    p.add_argument("--task", type=task_name, default=None,
                   help="NvM task (default: the checkpoint's, or 3v2)")
    p.add_argument("--region-size", type=number("[8, 68]"), default=20.0,
                   help="region side (m)")
    p.add_argument("--physics", default="v9",
                   help="physics preset: v9 or server19 (default %(default)s)")
    p.add_argument("--tuples", type=number("[1, 1e9]", integer=True), default=1000,
                   help="experience tuples to record (one per decision plus one terminal "
                        "tuple per recorded agent and episode)")
    p.add_argument("--agent", action="append", help="record only these agents (keeper_0, ...)")
    p.add_argument("--learn", action="store_true", help="keep learning while collecting")
    p.add_argument("--explore", action="store_true",
                   help="act exploring (default: greedy / NEAT champion)")
    p.add_argument("--seed", type=SEED, default=0, help="game seed")
    p.add_argument("--out", required=True,
                   help="output bag: a directory (rosbag2 bag) or a .mcap file (new unless "
                        "--force)")
    add_force(p)
    return p


def main(argv: list[str] | None = None) -> int:
    """Collect experience tuples into an MCAP bag."""
    args = parser().parse_args(argv)

    def body() -> int:
        check_output_file(args.out, args.checkpoint or [], args.force, folder_ok=True)
        if args.policy:
            task = TaskConfig.from_name(args.task or "3v2", args.region_size, args.physics)
            reps = [FixedPolicy(task, args.policy, args.seed)]
        else:
            reps = [load_representation(path) for path in args.checkpoint]
            task = reps[0].task
            if args.task and args.task != task.name:
                raise ValueError(f"{args.checkpoint[0]}: checkpoint is for {task.name}, "
                                 f"not {args.task}")
            task = TaskConfig(task.n_keepers, task.n_takers, task.region_size_m, args.physics)
            for r in reps:
                r.explore = args.explore
            if len(reps) not in (1, task.n_keepers):
                raise ValueError(f"--checkpoint: give one (shared) or {task.n_keepers} (one per "
                                 f"keeper of {task.name}), got {len(reps)}")
        agents = [f"keeper_{k}" for k in range(task.n_keepers)]
        unknown = [a for a in args.agent or [] if a not in agents]
        if unknown:
            raise ValueError(f"--agent {unknown[0]}: no such agent in {task.name}; valid: "
                             f"{agents}")
        result = play(task, reps, seed=args.seed, rows=args.tuples, learning=args.learn,
                      record=True, record_agents=args.agent)
        if len(result.experience) == 0:
            raise ValueError(f"no experience recorded for agents {args.agent}")
        # written under a temporary name and renamed: no partial bag under the final name
        write_experience(args.out, result.experience, overwrite=args.force)
        print(f"wrote {args.out}: {result.experience.summary()}; "
              f"{len(result.hold_time_s)} episodes played, mean hold "
              f"{result.hold_time_s.mean():.2f} s")
        return 0

    return run_cli("collect", body)


if __name__ == "__main__":
    sys.exit(main())
