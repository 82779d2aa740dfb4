"""Run the CLI sweep tables (tests/reliability/cli_tables.py) as a hostile user would and count
the outcomes by class: clean / cryptic / traceback / hang / wrong success / lost.

Each probe runs in a forked child (the CLI modules are imported once, before forking) with its
stderr captured and a time limit; the parent classifies what happened:
  clean      non-zero exit, exactly one `prog: error: ...` line naming what was wrong, nothing
             written, nothing earlier changed
  cryptic    non-zero exit and no traceback, but not one line, or not naming the problem
  traceback  an uncaught exception (the CLI would print a Python traceback)
  hang       still running after --timeout seconds (killed)
  wrong      exit 0 for a bad value (silent wrong success)
  lost       an output written for a bad value, or a file the clobber case protects changed
Usage: .venv/bin/python benchmarks/reliability_probe.py [--timeout 120] [--only CLI]
"""
from __future__ import annotations

import argparse
import collections
import hashlib
import importlib
import os
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "reliability"))

import cli_tables as T  # noqa: E402

CLASSES = ("clean", "cryptic", "traceback", "hang", "wrong", "lost")


def snapshot(path: Path) -> dict:
    if not path.exists():
        return {}
    files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


def run_forked(cli: str, argv: list[str], timeout: float) -> tuple[str, int, str]:
    """('exit'|'traceback'|'hang', status, stderr) of one CLI run in a forked child."""
    module, _, name = T.MAINS[cli].partition(":")
    main = getattr(importlib.import_module(module), name)
    err = tempfile.TemporaryFile()
    pid = os.fork()
    if pid == 0:  # child: stderr to the file, stdout to /dev/null
        os.dup2(err.fileno(), 2)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        code = 0
        try:
            code = main(list(argv)) or 0
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else 1
        except BaseException:
            traceback.print_exc()
            code = 99
        sys.stderr.flush()
        os._exit(int(code) & 0xFF)
    deadline = time.monotonic() + timeout
    status = None
    while time.monotonic() < deadline:
        done, st = os.waitpid(pid, os.WNOHANG)
        if done:
            status = os.waitstatus_to_exitcode(st)
            break
        time.sleep(0.05)
    kind = "exit"
    if status is None:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        kind, status = "hang", -9
    err.seek(0)
    text = err.read().decode(errors="replace")
    if "Traceback (most recent call last)" in text:
        kind = "traceback"
    return kind, status, text


def classify(kind, status, stderr, cli, needle, written, changed) -> str:
    if kind == "hang":
        return "hang"
    if kind == "traceback":
        return "traceback"
    if status == 0:
        return "lost" if changed else "wrong"
    if written or changed:
        return "lost"
    lines = T.error_lines(stderr)
    if len(lines) == 1 and lines[0].startswith(f"{cli}: error: ") and needle in lines[0]:
        return "clean"
    return "cryptic"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--timeout", type=float, default=120.0, help="seconds before a hang")
    p.add_argument("--only", action="append", help="only these CLIs")
    p.add_argument("--verbose", "-v", action="store_true", help="print every non-clean probe")
    args = p.parse_args(argv)
    for target in T.MAINS.values():  # import before forking: children start at once
        importlib.import_module(target.partition(":")[0])
    counts: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    bad: list[str] = []
    with tempfile.TemporaryDirectory() as tmp:
        fx = T.fixtures(Path(tmp) / "fx")
        table = [("bad value", c.cli, c.argv, c.needle, None) for c in T.BAD_VALUES]
        table += [("clobber", cli, a, "", keep) for cli, a, keep in T.CLOBBER]
        for group, cli, argv, needle, keep in table:
            if args.only and cli not in args.only:
                continue
            protected = Path(T.fill([keep], fx)[0]) if keep else None
            before = snapshot(protected) if protected else {}
            kind, status, stderr = run_forked(cli, T.fill(argv, fx), args.timeout)
            written = Path(fx["out"]).exists() or Path(fx["outdir"]).exists()
            changed = protected is not None and snapshot(protected) != before
            outcome = classify(kind, status, stderr, cli, needle, written, changed)
            counts[f"{group}: {cli}"][outcome] += 1
            if outcome != "clean":
                bad.append(f"{outcome:9s} {cli} {' '.join(argv)} -> {stderr.strip()[-200:]!r}")
            for out in (Path(fx["out"]), Path(fx["outdir"])):  # keep probes independent
                if out.is_dir():
                    import shutil
                    shutil.rmtree(out)
                elif out.exists():
                    out.unlink()
    header = f"{'class / CLI':28s} {'tried':>5s} " + " ".join(f"{c:>9s}" for c in CLASSES)
    print(header)
    total = collections.Counter()
    for key in sorted(counts):
        c = counts[key]
        total.update(c)
        print(f"{key:28s} {sum(c.values()):5d} " + " ".join(f"{c[k]:9d}" for k in CLASSES))
    print(f"{'total':28s} {sum(total.values()):5d} " + " ".join(f"{total[k]:9d}"
                                                            for k in CLASSES))
    if args.verbose or bad:
        for line in bad:
            print("  " + line)
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
