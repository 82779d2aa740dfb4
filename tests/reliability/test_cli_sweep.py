"""Every CLI with its bad-value table and every output with its clobber cases (issue 13): a
non-zero exit, exactly one clear stderr line naming what was wrong, no traceback, nothing
written, nothing earlier destroyed."""
import hashlib
from pathlib import Path

import pytest

import cli_tables as T


def snapshot(path: Path) -> dict:
    """Name -> sha256 of a file or of every file under a folder."""
    files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() for p in files}


@pytest.mark.timeout(300)
@pytest.mark.parametrize("case", T.BAD_VALUES, ids=lambda c: c.id)
def test_bad_value_gives_one_clear_line(case, fx):
    code, err = T.run_in_process(case.cli, T.fill(case.argv, fx))
    lines = T.error_lines(err)
    assert code != 0, f"exit 0 for a bad value; stderr: {err}"
    assert "Traceback" not in err
    assert len(lines) == 1, f"expected one error line, got: {err!r}"
    assert lines[0].startswith(f"{case.cli}: error: "), lines[0]
    assert case.needle in lines[0], f"{case.needle!r} not named in {lines[0]!r}"
    assert not Path(fx["out"]).exists() and not Path(fx["outdir"]).exists()


@pytest.mark.timeout(300)
@pytest.mark.parametrize("cli,argv,keep", T.CLOBBER, ids=lambda v: str(v)[:60])
def test_clobber_is_refused_and_nothing_changes(cli, argv, keep, fx):
    kept = Path(T.fill([keep], fx)[0])
    before = snapshot(kept)
    assert before
    code, err = T.run_in_process(cli, T.fill(argv, fx))
    lines = T.error_lines(err)
    assert code != 0 and "Traceback" not in err
    assert len(lines) == 1 and lines[0].startswith(f"{cli}: error: "), err
    assert any(w in lines[0] for w in ("already", "overlaps the input", "same file", "is a file",
                                       "--hours")), lines[0]
    assert snapshot(kept) == before
    assert not list(kept.parent.glob(".*.tmp*")), "a temporary file was left behind"


VALID = [("train", T.TRAIN), ("transfer", T.TRANSFER), ("collect", T.COLLECT),
         ("render", T.RENDER), ("sim_benchmark", ["--episodes", "2", "--policy", "random"]),
         ("recover", ["{bag}", "-o", "{out}"]),
         ("experiment", ["{scenario}", "--out", "{outdir}", "-q", "--workers", "1"]),
         ("plot", T.PLOT)]


@pytest.mark.timeout(600)
@pytest.mark.parametrize("cli,argv", VALID, ids=[v[0] for v in VALID])
def test_the_tables_base_commands_succeed(cli, argv, fx, tmp_path):
    """The bad-value rows differ from these only in the bad value, so their failures are the
    bad value's, not a broken base command."""
    f = {**fx, "out": str(tmp_path / "o.mcap" if cli in ("collect", "recover") else
                          tmp_path / "o.npz"), "outdir": str(tmp_path / "od")}
    code, err = T.run_in_process(cli, T.fill(argv, f))
    assert code == 0, err
    if cli != "sim_benchmark":
        assert Path(f["out"]).exists() or Path(f["outdir"]).exists()
    # a second run refuses to replace what the first wrote, --force allows it
    if cli in ("train", "transfer", "collect", "render", "recover", "plot"):
        assert T.run_in_process(cli, T.fill(argv, f))[0] != 0
        code, err = T.run_in_process(cli, T.fill(argv, f) + ["--force"])
        assert code == 0, err
