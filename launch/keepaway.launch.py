"""`ros2 launch keepaway keepaway.launch.py`: the graph `ros2 run keepaway bringup` starts.

The simulator, one keeper node per keeper of the task (with its representation or a benchmark
policy) and, with record:=true, the recorder, each a launch_ros Node running the package's
executable with the command line bringup would give it (bringup.make_children builds both, so the
two cannot drift apart). The launch ends when the simulator ends (episodes:=N or hours:=H, one is
required as for bringup); Ctrl-C (SIGINT) stops every node, keepers write their checkpoints and the
recorder closes its bag. `ros2 launch keepaway keepaway.launch.py --show-args` lists the arguments.
"""
from launch import LaunchDescription
from launch.actions import (DeclareLaunchArgument, EmitEvent, LogInfo, OpaqueFunction,
                            RegisterEventHandler)
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

# (launch argument, bringup option, default, description); an empty value is not passed on.
ARGUMENTS = [
    ("task", "--task", "3v2", "NvM: N keepers against M takers"),
    ("region_size", "--region-size", "20.0", "side of the square region (m)"),
    ("representation", "--representation", "cmac", "keepers' representation"),
    ("params", "--params", "", "JSON object of representation parameters"),
    ("policy", "--policy", "", "keepers act with this benchmark policy instead of learning"),
    ("seed", "--seed", "0", "seed of the game and the keepers"),
    ("mode", "--mode", "lockstep", "lockstep or realtime"),
    ("episodes", "--episodes", "0", "stop after N episodes (this or hours must be > 0)"),
    ("hours", "--hours", "0.0", "stop after H simulated hours"),
    ("decision_timeout", "--decision-timeout", "1.0", "lockstep: longest wait for a decision (s)"),
    ("out", "--out", "", "run directory: checkpoints (and the bag); default runs/<UTC time>; "
     "one holding an earlier run is refused unless force:=true"),
]
FLAGS = [  # (launch argument, bringup flag when true, flag when false ("": none), default, ...)
    ("noise", "--noise", "--no-noise", "true", "simulator noise"),
    ("force", "--force", "", "false", "replace an earlier run in out (its bag, checkpoints and "
     "logs are deleted first) and an existing bag:=PATH"),
]
RECORD = ("record", "false", "record the run (bag in <out>, or at bag:=PATH)")
BAG = ("bag", "", "where the recorder writes (default: bringup's, in the run directory)")
PARAMS_FILE = ("params_file", "", "ROS parameters file (YAML) given to every node")
SIGTERM_TIMEOUT_S = "60"  # after SIGINT: time to save checkpoints, close the bag (loaded machine)
RECORDER_DRAIN_S = 15.0  # after SIGINT the recorder records up to this long while keepers flush

# bringup's Child.module -> the package's executable running it
EXECUTABLES = {
    "keepaway_sim.ros.simulator_node": "simulator",
    "keeper_agents.ros.keeper_node": "keeper",
    "transfer_tools.ros.recorder_node": "recorder",
}


def _true(text: str) -> bool:
    return text.strip().lower() == "true"  # the arguments' choices admit only true and false


def bringup_argv(context) -> list[str]:
    """The bringup command line equivalent to this launch's arguments."""
    argv = []
    for name, option, _, _ in ARGUMENTS:
        value = LaunchConfiguration(name).perform(context)
        if option and value != "":
            argv += [option, value]
    for name, on, off, _, _ in FLAGS:
        flag = on if _true(LaunchConfiguration(name).perform(context)) else off
        argv += [flag] if flag else []
    if _true(LaunchConfiguration(RECORD[0]).perform(context)):
        bag = LaunchConfiguration(BAG[0]).perform(context)
        argv += ["--record", bag] if bag else ["--record"]
    return argv


def launch_spelling(message: str) -> str:
    """A bringup error with its options named as this launch's arguments."""
    import re
    names = [(option, name) for name, option, _, _ in ARGUMENTS]
    names += [(on, f"{name}:=true") for name, on, _, _, _ in FLAGS]
    names += [("--record", BAG[0])]
    for option, name in sorted(names, key=lambda o: -len(o[0])):
        message = re.sub(rf"(?<![\w-]){re.escape(option)}(?![\w-])", name, message)
    return message


def _nodes(context):
    from keepaway_sim.ros import bringup
    argv = bringup_argv(context)
    try:
        args = bringup.parse_args(argv, prog="keepaway.launch.py", spell=launch_spelling)
    except SystemExit as e:  # argparse printed what is wrong
        raise RuntimeError(f"invalid launch arguments (bringup {' '.join(argv)})") from e
    bringup.prepare_out(args)  # force:=true: the earlier run's files go before any node starts
    # every node gets SIGINT at once: the recorder records while keepers flush their last
    sim, keepers, recorder = bringup.make_children(args, recorder_drain_s=RECORDER_DRAIN_S)
    params_file = LaunchConfiguration(PARAMS_FILE[0]).perform(context)
    nodes = []
    for child in [c for c in (recorder, *keepers, sim) if c is not None]:
        arguments = [a for a in child.args if a != "--json"]  # JSON lines are for bringup
        nodes.append(Node(package="keepaway", executable=EXECUTABLES[child.module],
                          arguments=arguments, output="screen",
                          parameters=[params_file] if params_file else None,
                          sigterm_timeout=SIGTERM_TIMEOUT_S))
    simulator = nodes[-1]
    return [
        LogInfo(msg=f"keepaway: {args.task} {args.mode}, run directory {args.out}"
                + (f", recording to {args.record}" if args.record else "")),
        *nodes,
        RegisterEventHandler(OnProcessExit(target_action=simulator, on_exit=[
            LogInfo(msg="keepaway: the simulator ended; stopping the other nodes"),
            EmitEvent(event=Shutdown(reason="simulator ended"))])),
    ]


def generate_launch_description():
    declared = [DeclareLaunchArgument(name, default_value=default, description=description)
                for name, _, default, description in ARGUMENTS]
    declared += [DeclareLaunchArgument(name, default_value=default, description=description,
                                       choices=["true", "false"])
                 for name, _, _, default, description in FLAGS]
    declared += [DeclareLaunchArgument(RECORD[0], default_value=RECORD[1],
                                       description=RECORD[2], choices=["true", "false"]),
                 DeclareLaunchArgument(BAG[0], default_value=BAG[1], description=BAG[2]),
                 DeclareLaunchArgument(PARAMS_FILE[0], default_value=PARAMS_FILE[1],
                                       description=PARAMS_FILE[2])]
    return LaunchDescription([*declared, OpaqueFunction(function=_nodes)])
