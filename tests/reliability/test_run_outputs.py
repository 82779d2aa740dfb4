"""bringup (and so the launch file, which builds its nodes through bringup.parse_args) never
replaces an earlier run's bag, checkpoints or logs unless --force; with --force exactly the
files the new run writes go before it starts (issue 13). In-process: nothing is started."""
import hashlib
import io
from contextlib import redirect_stderr
from pathlib import Path

import pytest

from keepaway_sim.ros import bringup


def earlier_run(out: Path) -> dict:
    """A run directory as bringup --record leaves it (plus a file of the user's)."""
    for name, data in (("run.mcap", b"\x89MCAP0\r\n bag"), ("metadata.yaml", b"rosbag2: {}\n"),
                       ("checkpoints/keeper_0.npz", b"trained weights"),
                       ("logs/keeper_0.log", b"keeper_0 acting with cmac\n"),
                       ("notes.txt", b"the user's own file\n")):
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_bytes(data)
    return snapshot(out)


def snapshot(path: Path) -> dict:
    return {str(p.relative_to(path)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(path.rglob("*")) if p.is_file()}


def refused(argv: list[str]) -> str:
    """The one error line of a bringup command line its parser refuses (exit 2)."""
    err = io.StringIO()
    with redirect_stderr(err), pytest.raises(SystemExit) as e:
        bringup.parse_args(argv)
    assert e.value.code == 2, err.getvalue()
    lines = err.getvalue().strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


@pytest.mark.parametrize("record", [[], ["--record"]], ids=["no-record", "record"])
def test_an_earlier_run_in_out_is_refused_and_left_alone(tmp_path, record):
    out = tmp_path / "run"
    before = earlier_run(out)
    line = refused(["--hours", "1", *record, "--out", str(out)])
    assert line.startswith("bringup: error: --out ") and "already holds results" in line
    assert "--force" in line
    assert snapshot(out) == before


def test_an_existing_record_bag_is_refused(tmp_path):
    bag = tmp_path / "elsewhere" / "old.mcap"
    bag.parent.mkdir()
    bag.write_bytes(b"an earlier bag")
    line = refused(["--hours", "1", "--record", str(bag), "--out", str(tmp_path / "new")])
    assert f"--record {bag}: already exists" in line
    # the recorder writes metadata.yaml beside an X.mcap: another bag's is protected too
    other = tmp_path / "other"
    other.mkdir()
    (other / "metadata.yaml").write_text("rosbag2: {}\n")
    line = refused(["--hours", "1", "--record", str(other / "new.mcap"), "--out",
                    str(tmp_path / "new")])
    assert "metadata.yaml: already exists" in line
    assert bag.read_bytes() == b"an earlier bag" and not (tmp_path / "new").exists()


def test_force_deletes_only_what_the_new_run_writes(tmp_path):
    out = tmp_path / "run"
    earlier_run(out)
    args = bringup.parse_args(["--hours", "1", "--record", "--out", str(out), "--force"])
    assert snapshot(out)  # parsing changes nothing...
    bringup.prepare_out(args)  # ...the run's start does
    assert snapshot(out).keys() == {"notes.txt"}


def test_force_deletes_an_explicit_bag_directory(tmp_path):
    bag = tmp_path / "bagdir"
    bag.mkdir()
    (bag / "bagdir_0.mcap").write_bytes(b"old")
    (bag / "metadata.yaml").write_text("rosbag2: {}\n")
    args = bringup.parse_args(["--hours", "1", "--record", str(bag), "--out",
                               str(tmp_path / "run"), "--force"])
    bringup.prepare_out(args)
    assert not bag.exists()


def test_a_new_or_empty_out_is_fine(tmp_path):
    (tmp_path / "empty").mkdir()
    for out in (tmp_path / "new", tmp_path / "empty"):
        args = bringup.parse_args(["--hours", "1", "--record", "--out", str(out)])
        assert args.record == str(out / "run.mcap")
        bringup.prepare_out(args)  # without --force: nothing to delete, nothing deleted


def test_out_that_is_a_file_is_refused(tmp_path):
    f = tmp_path / "f"
    f.write_text("x")
    assert "is a file, expected a directory" in refused(["--hours", "1", "--out", str(f)])


def test_an_error_can_be_spelled_as_the_launch_arguments(tmp_path):
    out = tmp_path / "run"
    earlier_run(out)
    err = io.StringIO()
    with redirect_stderr(err), pytest.raises(SystemExit):
        bringup.parse_args(["--hours", "1", "--out", str(out)], prog="keepaway.launch.py",
                           spell=lambda m: m.replace("--force", "force:=true"))
    assert "pass force:=true" in err.getvalue()


def keeper_refusal(argv: list[str]) -> str | None:
    """The keeper's one error line for argv, or None if it is accepted."""
    from keeper_agents.ros import keeper_node
    err = io.StringIO()
    try:
        with redirect_stderr(err):
            keeper_node.parse_args(argv)
    except SystemExit as e:
        assert e.code == 2
        return err.getvalue().strip().splitlines()[-1]
    return None


def test_a_keeper_never_replaces_an_earlier_checkpoint_unless_continuing_or_forced(tmp_path):
    ckpt = tmp_path / "keeper_0.npz"
    assert keeper_refusal(["--checkpoint-out", str(ckpt)]) is None  # new: fine
    from keeper_agents.representations import make_representation
    from keepaway_sim import TaskConfig
    make_representation("cmac", TaskConfig(), {}, 0).save(ckpt)
    line = keeper_refusal(["--checkpoint-out", str(ckpt)])
    assert line and f"checkpoint_out {ckpt}: already exists" in line and "--force" in line
    assert keeper_refusal(["--checkpoint-out", str(ckpt), "--checkpoint", str(ckpt)]) is None
    assert keeper_refusal(["--checkpoint-out", str(ckpt), "--force"]) is None
    # a keeper that writes nothing (a policy, or no saving at all) replaces nothing
    assert keeper_refusal(["--checkpoint-out", str(ckpt), "--policy", "hand_coded"]) is None
    assert keeper_refusal(["--checkpoint-out", str(ckpt), "--no-save-on-exit",
                           "--checkpoint-every", "0"]) is None


def test_the_experiment_report_never_writes_into_the_runs_it_reads(tmp_path, capsys):
    from transfer_tools.experiments import report
    run = tmp_path / "run"
    run.mkdir()
    (run / "summary.json").write_text('{"finished": true}\n')
    for argv in (["--out", str(run / "summary.json")], ["--out", str(run / "results.md")],
                 ["--out", str(tmp_path / "doc.md"), "--img", str(run)],
                 ["--out", str(tmp_path / "doc.md"), "--img", str(run / "img")]):
        assert report.main([str(run), *argv]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("report: error: ") \
            and "overlaps the input" in err[0], err
    assert sorted(p.name for p in run.iterdir()) == ["summary.json"]
    assert (run / "summary.json").read_text() == '{"finished": true}\n'
    assert not (tmp_path / "doc.md").exists()
