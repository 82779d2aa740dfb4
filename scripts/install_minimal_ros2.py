"""Install keepaway's minimal `ros2` (scripts/ros2_run.py, `ros2 run` only) into VENV/bin.

Only a `ros2` that is keepaway's own (it holds MARKER) is ever replaced or removed: a real ros2cli
installed into the venv is left alone, wherever it is. When a real `ros2` exists elsewhere on PATH
the minimal one is not needed and keepaway's own copy is removed.
"""
import argparse
import os
import pathlib
import sys

MARKER = "# keepaway-minimal-ros2: written by scripts/setup.sh; it may replace this file"


def is_ours(path: pathlib.Path) -> bool:
    """True if path is a file that keepaway's set-up wrote (its marker in the first lines)."""
    try:
        with open(path, "rb") as f:
            head = f.read(4096).decode("utf-8", "replace")
    except OSError:
        return False
    return MARKER in head.splitlines()[:5]


def other_ros2(venv_bin: pathlib.Path, path: str) -> str | None:
    """An executable `ros2` on PATH outside venv_bin, if any."""
    for folder in path.split(os.pathsep):
        if not folder or pathlib.Path(folder).resolve() == venv_bin.resolve():
            continue
        candidate = pathlib.Path(folder) / "ros2"
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    return None


def install(venv: pathlib.Path, source: pathlib.Path, path: str) -> str:
    """Write, replace, remove or leave VENV/bin/ros2; returns what was done (one line)."""
    target = venv / "bin" / "ros2"
    if (target.exists() or target.is_symlink()) and not is_ours(target):
        return f"{target} is not keepaway's minimal ros2 (no marker): left alone"
    found = other_ros2(target.parent, path)
    if found is not None:
        if target.exists():
            target.unlink()
        return f"a real ros2 exists ({found}): the minimal one is not installed"
    text = f"#!{venv / 'bin' / 'python'}\n{MARKER}\n{source.read_text()}"
    tmp = target.with_name(".ros2.keepaway-tmp")
    tmp.write_text(text)
    tmp.chmod(0o755)
    os.replace(tmp, target)
    return f"minimal ros2 (run only) written to {target}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--venv", type=pathlib.Path, required=True)
    parser.add_argument("--source", type=pathlib.Path, required=True, help="scripts/ros2_run.py")
    args = parser.parse_args(argv)
    print(f"ros2: {install(args.venv, args.source, os.environ.get('PATH', ''))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
