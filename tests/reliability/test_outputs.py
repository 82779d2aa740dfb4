"""The shared output rules (keepaway_sim.outputs): no clobbering, no writing over an input, no
path leaving the output folder, temporary name then rename, nothing left on failure."""
import os

import pytest

from keepaway_sim.outputs import (OutputError, atomic_path, atomic_write_text, check_output_dir,
                                  check_output_file, child, safe_name)


def test_existing_file_needs_force(tmp_path):
    f = tmp_path / "a.npz"
    assert check_output_file(f) == f
    f.write_text("old")
    with pytest.raises(OutputError, match="already exists; pass --force"):
        check_output_file(f)
    assert check_output_file(f, force=True) == f


@pytest.mark.parametrize("force", [False, True])
def test_an_input_is_never_an_output(tmp_path, force):
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "x.mcap").write_text("data")
    for out in (bag, bag / "x.mcap", bag / "new.npz", tmp_path / "." / "bag"):
        with pytest.raises(OutputError, match="overlaps the input"):
            check_output_file(out, [bag], force=force, folder_ok=True)
    link = tmp_path / "link.mcap"
    link.symlink_to(bag / "x.mcap")
    with pytest.raises(OutputError, match="overlaps the input"):
        check_output_file(link, [bag / "x.mcap"], force=force)
    with pytest.raises(OutputError, match="overlaps the input"):  # a folder holding an input
        check_output_dir(tmp_path, [bag / "x.mcap"], force=force)


def test_output_folders(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError, match="is a file"):
        check_output_dir(tmp_path / "file")
    with pytest.raises(OutputError, match="is a file, not a directory"):
        check_output_dir(tmp_path / "file" / "sub")
    run = tmp_path / "run"
    run.mkdir()
    assert check_output_dir(run) == run  # empty: fine
    (run / "config.json").write_text("{}")
    with pytest.raises(OutputError, match="already holds results"):
        check_output_dir(run)
    assert check_output_dir(run, force=True) == run
    assert check_output_dir(run, resume=True) == run
    with pytest.raises(OutputError, match="is a directory"):
        check_output_file(run)


@pytest.mark.parametrize("name", ["../victim", "/etc/passwd", "a/b", "..", "", ".x", "a\\b",
                                  "x\0y", 5])
def test_unsafe_names(name):
    with pytest.raises(OutputError):
        safe_name(name)


def test_child_stays_inside(tmp_path):
    assert child(tmp_path, "trials", "a.csv") == tmp_path / "trials" / "a.csv"
    for parts in (("..", "x"), ("/tmp/x",), ("a", "..", "..", "x")):
        with pytest.raises(OutputError, match="leaves the output folder"):
            child(tmp_path, *parts)
    (tmp_path / "out").symlink_to("/tmp")
    with pytest.raises(OutputError):
        child(tmp_path, "out", "x")


def test_atomic_write_replaces_only_on_success(tmp_path):
    f = tmp_path / "r.json"
    f.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_path(f) as tmp:
            tmp.write_text("half")
            assert tmp.parent == f.parent and tmp.suffix == ".json"
            raise RuntimeError("crash")
    assert f.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]
    atomic_write_text(f, "new")
    assert f.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]
    assert oct(f.stat().st_mode & 0o777) == oct(0o666 & ~_umask())


def test_a_folder_written_atomically(tmp_path):
    d = tmp_path / "bagdir"
    with atomic_path(d) as tmp:
        tmp.mkdir()
        (tmp / "metadata.yaml").write_text("x")
    assert (d / "metadata.yaml").read_text() == "x"
    with pytest.raises(KeyboardInterrupt):
        with atomic_path(tmp_path / "other") as tmp:
            tmp.mkdir()
            (tmp / "a").write_text("x")
            raise KeyboardInterrupt
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bagdir"]


def _umask():
    m = os.umask(0)
    os.umask(m)
    return m
