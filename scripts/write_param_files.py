"""Write config/*.yaml: every node's parameters with their defaults (`--params-file` files).

Run after changing a node's config dataclass or rules; tests/params checks the files are current.
    .venv/bin/python scripts/write_param_files.py [--check]
"""
import argparse
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from keepaway_sim.ros.param_files import PARAM_FILES, render  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if a file is not current")
    args = ap.parse_args(argv)
    stale = []
    for name in PARAM_FILES:
        path = ROOT / "config" / name
        text = render(name)
        if path.is_file() and path.read_text() == text:
            continue
        stale.append(name)
        if not args.check:
            path.parent.mkdir(exist_ok=True)
            path.write_text(text)
            print(f"wrote {path}")
    if args.check and stale:
        print(f"not current: {', '.join(stale)}; run scripts/write_param_files.py")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
