"""Every bag reader against every damaged-bag fixture: a clean one-line error or a correct
(partial) read, never a traceback or a hang; `recover` salvages exactly the intact chunks."""
from __future__ import annotations

import pytest

from damaged_bags import build_fixtures
from keepaway_sim.cli.render import main as render_main
from transfer_tools.bag import BagError, BagReader, NothingToRecoverError, recover
from transfer_tools.cli.recover import main as recover_main
from transfer_tools.cli.transfer import main as transfer_main
from transfer_tools.experience.table import read_experience
from transfer_tools.replay.schedule import ReplayOptions, plan_replay, schedule

pytestmark = pytest.mark.timeout(120)


@pytest.fixture(scope="session")
def fixtures(tmp_path_factory):
    return {f.name: f for f in build_fixtures(tmp_path_factory.mktemp("damaged"))}


NAMES = [
    *[f"bitflip_chunk{k}" for k in range(1, 5)], "zstd_corrupt_chunk2", "length_corrupt_chunk3",
    *[f"truncated_{n}" for n in ("in_header", "in_chunk1", "after_chunk1", "in_chunk2",
                                 "in_chunk4", "before_summary", "in_summary", "footer_gone",
                                 "magic_gone")],
    "no_summary", "empty_file", "not_mcap", "dir_without_metadata", "dir_bad_metadata",
    "dir_bitflip_chunk2"]
UNDAMAGED = {"no_summary", "dir_without_metadata"}  # readable as they are
TOTAL = 122


def _read_all(path):
    return sum(1 for _ in BagReader(path).messages())


def _topics(path):
    return sum(t.message_count for t in BagReader(path).topics.values())


def _experience(path):
    return len(read_experience(path))


def _replay(path):
    plan = plan_replay(BagReader(path), ReplayOptions(first_episode=0, last_episode=9))
    return sum(1 for _ in schedule(plan))


# reader -> (function, its result on an intact bag, whether it reads the chunks)
READERS = {"messages": (_read_all, TOTAL, True), "topics": (_topics, TOTAL, False),
           "experience": (_experience, 40, True), "replay": (_replay, TOTAL, True)}


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("reader", sorted(READERS))
def test_library_readers(fixtures, name, reader):
    fixture = fixtures[name]
    func, expected, reads_chunks = READERS[reader]
    try:
        got = func(fixture.path)
    except BagError as exc:
        text = str(exc)
        assert name not in UNDAMAGED, text
        assert "\n" not in text and fixture.path.name in text
        return
    assert name in UNDAMAGED or not reads_chunks, f"{name}: damaged bag read without an error"
    assert got == expected  # the summary's counts, where only they were read


def _cli(main, argv, capsys):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.err


@pytest.mark.parametrize("name", NAMES)
def test_cli_readers(fixtures, name, tmp_path, capsys):
    fixture = fixtures[name]
    runs = {
        "render": (render_main, [str(fixture.path), "--episode", "1", "--no-gif",
                                 "--out-dir", str(tmp_path)]),
        "transfer": (transfer_main, ["--method", "policy_to_value", "--bag", str(fixture.path),
                                     "--target", "rbf", "--target-params", '{"n_tilings": 4}',
                                     "--params", '{"passes": 1}', "--quiet",
                                     "--out", str(tmp_path / "t.npz")]),
    }
    for tool, (main, argv) in runs.items():
        code, err = _cli(main, argv, capsys)
        if name in UNDAMAGED and tool == "render":
            assert code == 0, err
            continue
        if code == 0:
            assert name in UNDAMAGED, f"{tool} on {name}: damaged bag accepted"
            continue
        lines = err.strip().splitlines()
        assert code == 1 and len(lines) == 1, (tool, err)
        assert lines[0].startswith(f"{tool}: error: ") and "Traceback" not in err


@pytest.mark.parametrize("name", NAMES)
def test_recover_salvages_exactly_the_intact_chunks(fixtures, name, tmp_path, capsys):
    fixture = fixtures[name]
    out = tmp_path / "out"
    if fixture.intact is None:
        with pytest.raises(BagError):
            recover(fixture.path, out)
        assert not out.exists() and not list(tmp_path.iterdir())
        code, err = _cli(recover_main, [str(fixture.path), "-o", str(out)], capsys)
        assert code == 1 and len(err.strip().splitlines()) == 1
        return
    report = recover(fixture.path, out)
    assert report.messages == fixture.intact
    again = BagReader(out)
    assert again.message_count == fixture.intact
    assert (out / "metadata.yaml").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temporary left
    damaged = name not in UNDAMAGED and not name.startswith("dir_bad")
    assert bool(report.skipped) == (damaged and "magic_gone" not in name
                                    and "before_summary" not in name
                                    and "after_chunk1" not in name)
