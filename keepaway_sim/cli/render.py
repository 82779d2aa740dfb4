"""Render a Keepaway episode to an animated GIF and a PNG strip (module entry point of render).

Wired as ``ros2 run keepaway render``. Either plays an episode in-process, or, given a BAG,
renders a recorded episode from the simulator's field markers in it. Examples:
    python -m keepaway_sim.cli.render --task 3v2 --policy hand_coded --seed 0 --out-dir runs/render
    ros2 run keepaway render runs/demo --episode 3
"""

from __future__ import annotations

import sys
from pathlib import Path

from keepaway_sim.cli.args import SEED, Parser, add_force, number, task_name
from keepaway_sim.game import KeepawayGame
from keepaway_sim.outputs import atomic_path, check_output_file
from keepaway_sim.policies import POLICIES, make_policy
from keepaway_sim.render import record_episode, save_gif, save_strip
from keepaway_sim.task import TaskConfig


def build_parser() -> Parser:
    p = Parser(prog="render", description=__doc__.splitlines()[0])
    p.add_argument("bag", nargs="?", help="render a recorded episode of this bag (directory or "
                   ".mcap) instead "
                   "(its /keepaway/field markers; --task/--policy/--seed are then unused)")
    p.add_argument("--task", type=task_name, default="3v2",
                   help="N keepers 'v' M takers, e.g. 3v2, 4v3")
    p.add_argument("--region", type=number("[8, 68]"), default=20.0,
                   help="region side in metres")
    p.add_argument("--physics", default="v9",
                   help="physics preset: v9 or server19 (default %(default)s)")
    p.add_argument("--policy", default="hand_coded", choices=sorted(POLICIES),
                   help="keeper policy")
    p.add_argument("--seed", type=SEED, default=0, help="game seed")
    p.add_argument("--episode", type=number("[0, 1e6]", integer=True), default=0,
                   help="which episode of the seed (or of the bag) to render")
    p.add_argument("--no-noise", action="store_true", help="switch physics noise off")
    p.add_argument("--max-cycles", type=number("[1, 1e6]", integer=True), default=600,
                   help="stop rendering after this many")
    p.add_argument("--out-dir", default="runs/render", help="output directory")
    p.add_argument("--gif", default=None, help="GIF path (default: <out-dir>/<name>.gif)")
    p.add_argument("--strip", default=None, help="PNG strip path (default: <out-dir>/<name>.png)")
    p.add_argument("--panels", type=number("[1, 100]", integer=True), default=8,
                   help="snapshots in the PNG strip")
    p.add_argument("--fps", type=number("[1, 100]", integer=True), default=None,
                   help="GIF frames per second (default: real time)")
    p.add_argument("--no-gif", action="store_true", help="only write the PNG strip")
    add_force(p)
    return p


def main(argv: list[str] | None = None) -> int:
    """Render one episode; prints the files written and the episode's outcome."""
    args = build_parser().parse_args(argv)
    if args.bag is not None:
        return render_bag(args)
    try:
        task = TaskConfig.from_name(args.task, args.region, args.physics)
        check_counts(args)
        name = f"keepaway_{task.name}_{args.policy}_seed{args.seed}_ep{args.episode}"
        check_outputs(args, name)
        game = KeepawayGame(task, seed=args.seed, noise=not args.no_noise)
        policy = make_policy(args.policy, task, args.seed)
        for _ in range(args.episode):
            record_episode(game, policy, max_cycles=10**9)
            game.reset()
        frames = record_episode(game, policy, max_cycles=args.max_cycles)
    except ValueError as exc:
        print(f"render: error: {exc}", file=sys.stderr)
        return 2
    write(args, frames, name, args.fps or 10)
    last = frames[-1]
    print(f"episode {last['episode']}: {last['cycle'] / 10:.1f} s, "
          f"{last['end_reason'] or 'not finished'} ({len(frames)} frames)")
    return 0


def check_counts(args) -> None:
    """ValueError unless the episode and the counts are in range."""
    if args.episode < 0 or args.max_cycles < 1 or args.panels < 1 or (
            args.fps is not None and args.fps < 1):
        raise ValueError("--episode must be >= 0; --max-cycles, --panels, --fps >= 1")


def output_paths(args, name: str) -> tuple[Path, Path | None]:
    """(strip, gif or None) for an episode named `name`."""
    out = Path(args.out_dir)
    strip = Path(args.strip) if args.strip else out / f"{name}.png"
    gif = None if args.no_gif else Path(args.gif) if args.gif else out / f"{name}.gif"
    return strip, gif


def check_outputs(args, name: str) -> None:
    """ValueError before any work if an output is a folder, would replace the bag or an earlier
    image (without --force), or --out-dir is a file."""
    if Path(args.out_dir).exists() and not Path(args.out_dir).is_dir():
        raise ValueError(f"--out-dir {args.out_dir}: is a file, expected a directory")
    strip, gif = output_paths(args, name)
    check_output_file(strip, [args.bag], args.force, "--strip")
    if gif is not None:
        check_output_file(gif, [args.bag], args.force, "--gif")
        if gif.absolute() == strip.absolute():
            raise ValueError(f"--gif and --strip are the same file {gif}")


def write(args, frames: list[dict], name: str, fps: int) -> None:
    """The PNG strip and (unless --no-gif) the GIF, each via a temporary name; prints paths."""
    strip, gif = output_paths(args, name)
    with atomic_path(strip) as tmp:
        save_strip(frames, str(tmp), n_panels=args.panels)
    print(f"strip: {strip}")
    if gif is not None:
        with atomic_path(gif) as tmp:
            save_gif(frames, str(tmp), fps=fps)
        print(f"gif: {gif}")


def render_bag(args) -> int:
    """Render episode --episode of a recorded bag from its field markers (no ROS needed)."""
    from transfer_tools.bag import BagError
    from transfer_tools.replay.recorded_episodes import episode_frames, frame_spacing_cycles
    try:
        check_counts(args)
        name = f"{Path(args.bag).stem}_ep{args.episode}"
        check_outputs(args, name)
        frames = episode_frames(args.bag, args.episode)[:args.max_cycles]
    except (BagError, ValueError, OSError) as exc:
        print(f"render: error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 1
    spacing = frame_spacing_cycles(frames)
    write(args, frames, name, args.fps or max(1, round(10 / spacing)))
    last = frames[-1]
    print(f"episode {args.episode} of {args.bag}: {len(frames)} frames, one per {spacing} "
          f"cycle(s), to {last['cycle'] / 10:.1f} s, {last['end_reason'] or 'not finished'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
