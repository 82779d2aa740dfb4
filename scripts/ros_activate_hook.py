"""Make `source VENV/bin/activate` give the environment a sourced ROS 2 install space gives.

The real ROS 2 tools find packages through the ament index in AMENT_PREFIX_PATH (ros2 run/pkg/
interface/launch fail without it); a sourced Jazzy install also sets CMAKE_PREFIX_PATH, ROS_DISTRO,
ROS_VERSION and ROS_PYTHON_VERSION. The venv's prefix is prepended (an overlay, as `source
install/setup.bash` does) and `deactivate` restores every variable as it was before. Library paths
need nothing here: the wheels' bootstrapper sets LD_LIBRARY_PATH for every Python of the venv.
Re-running this script replaces its earlier blocks, so the result does not depend on how often.
"""
import argparse
import pathlib
import sys

BEGIN = "# >>> keepaway ROS 2 environment (scripts/ros_activate_hook.py) >>>"
END = "# <<< keepaway ROS 2 environment <<<"
PREPENDED = ("AMENT_PREFIX_PATH", "CMAKE_PREFIX_PATH")
FIXED = {"ROS_DISTRO": "jazzy", "ROS_VERSION": "2", "ROS_PYTHON_VERSION": "3"}
VARIABLES = (*PREPENDED, *FIXED)
DEACTIVATE = "deactivate () {"

# Inside deactivate: put back what activation changed (POSIX sh; bash and zsh source this file).
RESTORE = [
    '    if [ -n "${_KEEPAWAY_ROS_ENV:-}" ] ; then',
    f'        for _keepaway_var in {" ".join(VARIABLES)} ; do',
    '            if eval "[ -n \\"\\${_KEEPAWAY_OLD_$_keepaway_var+x}\\" ]" ; then',
    '                eval "export $_keepaway_var=\\"\\$_KEEPAWAY_OLD_$_keepaway_var\\""',
    '                unset "_KEEPAWAY_OLD_$_keepaway_var"',
    '            else',
    '                unset "$_keepaway_var"',
    '            fi',
    '        done',
    '        unset _keepaway_var _KEEPAWAY_ROS_ENV',
    '    fi',
]

# At the end of activate (after `deactivate nondestructive` restored any earlier activation).
APPLY = [
    f'for _keepaway_var in {" ".join(VARIABLES)} ; do',
    '    if eval "[ -n \\"\\${$_keepaway_var+x}\\" ]" ; then',
    '        eval "_KEEPAWAY_OLD_$_keepaway_var=\\"\\$$_keepaway_var\\""',
    '    fi',
    'done',
    'unset _keepaway_var',
    '_KEEPAWAY_ROS_ENV=1',
    *[f'export {v}="$VIRTUAL_ENV${{{v}:+:${v}}}"' for v in PREPENDED],
    *[f'export {k}={v}' for k, v in FIXED.items()],
]


def strip_blocks(lines: list[str]) -> list[str]:
    """lines without any earlier keepaway block."""
    out, inside = [], False
    for line in lines:
        if line.strip() == BEGIN:
            inside = True
        elif line.strip() == END:
            inside = False
        elif not inside:
            out.append(line)
    return out


def patch(text: str) -> str:
    lines = strip_blocks(text.splitlines())
    try:
        at = next(i for i, line in enumerate(lines) if line.strip() == DEACTIVATE)
    except StopIteration:
        raise SystemExit(f"ros_activate_hook: no '{DEACTIVATE}' line in the activate script; "
                         "this Python's venv template is not the one this hook knows") from None
    lines[at + 1:at + 1] = [f"    {BEGIN}", *RESTORE, f"    {END}"]
    lines += [BEGIN, *APPLY, END]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--venv", type=pathlib.Path, required=True)
    args = parser.parse_args(argv)
    script = args.venv / "bin" / "activate"
    new = patch(script.read_text())
    if new != script.read_text():
        script.write_text(new)
    print(f"ros_activate_hook: {script} sets {', '.join(VARIABLES)}; deactivate restores them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
