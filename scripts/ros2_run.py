"""Minimal `ros2` for machines without ros2cli (none is on PyPI): implements only `ros2 run`.

`ros2 run PKG EXE [args...]` resolves like ros2run: the first prefix in AMENT_PREFIX_PATH (then
this venv) whose ament index lists PKG, then the executable <prefix>/lib/PKG/EXE. A real `ros2`
later on PATH always wins: this one hands the whole command line to it.
"""
import os
import sys

FULL_CLI = ("the full ROS 2 command line comes with a ROS 2 Jazzy install "
            "(apt: ros-jazzy-ros-base, then source /opt/ros/jazzy/setup.bash)")
USAGE = "usage: ros2 run PACKAGE EXECUTABLE [args ...]"


def real_ros2() -> str | None:
    """Another `ros2` on PATH than this file, if any."""
    me = os.path.realpath(sys.argv[0])
    for folder in os.environ.get("PATH", "").split(os.pathsep):
        candidate = os.path.join(folder, "ros2")
        if (os.path.isfile(candidate) and os.access(candidate, os.X_OK)
                and os.path.realpath(candidate) != me):
            return candidate
    return None


def prefixes() -> list[str]:
    found = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    if sys.prefix not in found:
        found.append(sys.prefix)
    return found


def package_prefix(package: str) -> str | None:
    for prefix in prefixes():
        marker = os.path.join(prefix, "share", "ament_index", "resource_index", "packages", package)
        if os.path.isfile(marker):
            return prefix
    return None


def run(package: str, executable: str, args: list[str]) -> int:
    prefix = package_prefix(package)
    if prefix is None:
        print(f"ros2 run: package '{package}' not found in AMENT_PREFIX_PATH or {sys.prefix}",
              file=sys.stderr)
        return 1
    path = os.path.join(prefix, "lib", package, executable)
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        folder = os.path.join(prefix, "lib", package)
        known = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
        print(f"ros2 run: no executable '{executable}' in package '{package}' "
              f"(found: {', '.join(known) or 'none'})", file=sys.stderr)
        return 1
    os.execv(path, [path, *args])
    return 1  # not reached


def main(argv: list[str]) -> int:
    other = None if os.environ.get("KEEPAWAY_MINIMAL_ROS2") else real_ros2()
    if other is not None:
        os.environ["KEEPAWAY_MINIMAL_ROS2"] = "1"  # another minimal copy must not hand it back
        os.execv(other, [other, *argv])
    if not argv or argv[0] in ("-h", "--help"):
        print(f"{USAGE}\nThis minimal ros2 provides only 'run'; {FULL_CLI}.")
        return 0 if argv else 2
    if argv[0] != "run":
        print(f"ros2: only 'ros2 run' is provided here ('{argv[0]}' is not); {FULL_CLI}.",
              file=sys.stderr)
        return 2
    rest = argv[1:]
    if rest and rest[0] in ("-h", "--help"):
        print(USAGE)
        return 0
    if len(rest) < 2:
        print(f"ros2 run: {USAGE}", file=sys.stderr)
        return 2
    return run(rest[0], rest[1], rest[2:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
