"""End to end: every scenario's --quick variant, resuming an interrupted run, the process pool
and the Ray path. (A transfer arm above its untrained target: test_transfer_starts_higher.py,
a file of its own so that pytest-xdist runs it beside this one.)"""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from transfer_tools.experiments import cli
from transfer_tools.experiments.config import load, scenario_names, to_dict
from transfer_tools.experiments.files import trial_paths
from transfer_tools.experiments.runner import run

# CPU-bound learning runs (the module fixture plays every scenario's quick variant): on 2 shared
# cores beside other test workers they take several times their serial 2 minutes.
pytestmark = pytest.mark.timeout(1800)

RESUME = "ort_task_transfer"
FIRST_TRIAL = 2  # jobs: trial 0 of each of RESUME's two arms (the runner's order: trial by trial)
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_runs(tmp_path_factory):
    """Every shipped scenario's quick variant, run once through the CLI (in-process trials)."""
    root = tmp_path_factory.mktemp("quick")
    codes = {name: cli.main([name, "--quick", "--workers", "1", "--quiet",
                             "--out", str(root / name)]) for name in scenario_names()}
    return root, codes


def trial_files(out: Path, pattern: str = "*.csv") -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes()
            for p in sorted(out.glob(f"trials/*/{pattern}"))}


def first_trial_files(out: Path) -> dict[str, bytes]:
    files = trial_files(out, "trial_000.csv")
    assert len(files) == FIRST_TRIAL, files.keys()
    return files


def strict_json(constant: str):
    raise AssertionError(f"{constant} is not JSON")


def strip_wall(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if "wall" not in k}


@pytest.mark.parametrize("name", scenario_names())
def test_quick_run_writes_well_formed_results(quick_runs, name):
    root, codes = quick_runs
    assert codes[name] == 0
    out = root / name
    sc = load(name, quick=True)
    saved = yaml.safe_load((out / "config.yaml").read_text())
    assert saved["quick"] is True
    assert saved["arms"] == json.loads(json.dumps(to_dict(sc)["arms"]))
    for arm in sc.arms:
        for i in range(sc.trials):
            csv_path, json_path = trial_paths(out, arm.name, i)
            meta = json.loads(json_path.read_text(), parse_constant=strict_json)
            with csv_path.open() as f:
                rows = list(csv.DictReader(f))
            phases = [r["phase"] for r in rows]
            expected = [p for p, on in (("source", arm.source and arm.source.hours > 0),
                                        ("collect", arm.collect), ("target", True)) if on]
            assert list(dict.fromkeys(phases)) == expected
            total = np.array([float(r["total_hours"]) for r in rows])
            assert np.all(np.diff(total) > 0)  # episodes in time order across phases
            target = [r for r in rows if r["phase"] == "target"]
            hours = float(target[-1]["phase_hours"])
            if meta["info"].get("curve") == "champion":  # one point per generation's champion
                assert len(target) == meta["info"]["generations"] >= 2
                assert 0 < hours <= arm.target.hours
            else:
                assert arm.target.hours - 0.02 < hours <= arm.target.hours  # last episode
            assert float(target[0]["total_hours"]) == pytest.approx(
                meta["offset_hours"] + float(target[0]["phase_hours"]))
            assert all(float(r["hold_time_s"]) > 0 for r in rows)
            if arm.collect is not None:
                assert meta["info"]["tuples"] == arm.collect.tuples
    summary = json.loads((out / "summary.json").read_text(), parse_constant=strict_json)
    assert summary["quick"] is True and summary["trials"] == sc.trials
    assert len(summary["comparisons"]) == len(sc.comparisons)
    assert [c["verdict"] for c in summary["claims"]] == ["not assessed (quick run)"] * len(
        sc.claims)
    with (out / "curves.csv").open() as f:
        curves = list(csv.DictReader(f))
    assert {r["arm"] for r in curves} == {a.name for a in sc.arms}
    for r in curves:
        if r["mean_s"] and int(r["n"]) >= 2:
            assert float(r["ci_low_s"]) <= float(r["mean_s"]) <= float(r["ci_high_s"])
    with (out / "tests.csv").open() as f:
        tests = list(csv.DictReader(f))
    assert all(0.0 <= float(r["p"]) <= 1.0 for r in tests if r["p"])
    png = (out / f"{name}.png").read_bytes()
    assert png.startswith(PNG_MAGIC) and len(png) > 10_000


def test_interrupted_run_resumes_to_the_uninterrupted_result(quick_runs, tmp_path):
    root, _ = quick_runs
    sc = load(RESUME, quick=True)
    out = tmp_path / "resumed"
    first = run(sc, out, quick=True, limit=1, progress=False)
    assert (first.ran, first.remaining, first.summary) == (1, 3, None)
    done = trial_files(out)
    stamp = {k: (out / k).stat().st_mtime_ns for k in done}

    def crash_after_first(result):  # a kill after one more trial has been written
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        run(sc, out, quick=True, progress=False, on_result=crash_after_first)
    assert len(trial_files(out)) == 2 and not list(out.glob("trials/*/.*.tmp"))
    last = run(sc, out, quick=True, progress=False)
    assert (last.ran, last.skipped, last.remaining) == (2, 2, 0)
    assert all((out / k).stat().st_mtime_ns == stamp[k] for k in done)  # not redone
    assert trial_files(out) == trial_files(root / RESUME)
    ours = json.loads((out / "summary.json").read_text())
    theirs = json.loads((root / RESUME / "summary.json").read_text())
    assert strip_wall(ours) == strip_wall(theirs)
    assert (out / "curves.csv").read_bytes() == (root / RESUME / "curves.csv").read_bytes()


def test_out_dir_of_another_config_is_refused(quick_runs, capsys):
    root, _ = quick_runs
    assert cli.main([RESUME, "--quick", "--seed", "3", "--out", str(root / RESUME)]) == 2
    err = capsys.readouterr().err
    assert "holds results of a different config" in err and "seed differ" in err


def test_new_claims_re_read_finished_trials(quick_runs, tmp_path):
    """Analysis-only settings (claims, threshold, blocks) may change: the finished trials are
    kept and re-summarised with the new settings, and config.yaml records them."""
    import shutil
    from dataclasses import replace
    root, _ = quick_runs
    out = tmp_path / "reread"
    shutil.copytree(root / RESUME, out)
    before = trial_files(out)
    sc = load(RESUME, quick=True)
    sc = replace(sc, threshold_s=4.0, claims=sc.claims[:1])
    again = run(sc, out, quick=True, progress=False)
    assert (again.ran, again.remaining) == (0, 0)
    assert trial_files(out) == before
    summary = json.loads((out / "summary.json").read_text())
    assert summary["threshold_s"] == 4.0 and len(summary["claims"]) == 1
    assert yaml.safe_load((out / "config.yaml").read_text())["threshold_s"] == 4.0


def test_baseline_longer_than_transfer_is_read_over_its_whole_run(tmp_path):
    """The paper-scale NEAT scenario's quick variant: the baseline runs twice as long as the
    transfer arm; the comparison stops at transfer's end, the baseline claims read all of it."""
    from transfer_tools.experiments.config import SCENARIO_DIR
    path = SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper.yaml"
    assert cli.main([str(path), "--quick", "--workers", "1", "--quiet",
                     "--out", str(tmp_path / "p")]) == 0
    summary = json.loads((tmp_path / "p" / "summary.json").read_text())
    target = summary["comparisons"][0]["target"]
    assert (target["horizon_h"], target["transfer_run_h"]) == (0.2, 0.2)
    assert target["baseline_run_h"] == pytest.approx(0.4)
    claims = {c["metric"]: c for c in summary["claims"]}
    best = claims["best_block_s"]
    assert best["ours"] == [target["transfer_best_s"], target["baseline_best_s"]]
    assert best["verdict"] == "not assessed (quick run)"


def test_process_pool_gives_the_same_curves(quick_runs, tmp_path):
    """The same small run (trial 0 of each arm, one job per worker) as the in-process one."""
    root, _ = quick_runs
    sc = load(RESUME, quick=True)
    out = run(sc, tmp_path / "pool", quick=True, workers=2, limit=FIRST_TRIAL, progress=False)
    assert out.ran == FIRST_TRIAL
    assert trial_files(tmp_path / "pool") == first_trial_files(root / RESUME)


@pytest.mark.slow
def test_ray_local_gives_the_same_curves(quick_runs, tmp_path):
    """The same small run on a local Ray cluster (its start-up is most of the cost)."""
    pytest.importorskip("ray")
    root, _ = quick_runs
    sc = load(RESUME, quick=True)
    out = run(sc, tmp_path / "ray", quick=True, workers=2, ray_address="local",
              limit=FIRST_TRIAL, progress=False)
    assert (out.ran, out.remaining) == (FIRST_TRIAL, FIRST_TRIAL)
    assert trial_files(tmp_path / "ray") == first_trial_files(root / RESUME)


def test_missing_ray_is_one_clear_error(monkeypatch, tmp_path, capsys):
    import builtins
    real = builtins.__import__

    def no_ray(name, *args, **kwargs):
        if name == "ray":
            raise ImportError("no ray")
        return real(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_ray)
    assert cli.main([RESUME, "--quick", "--ray", "local", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == (
        "experiment: error: --ray needs the optional Ray extra: "
        "pip install -r requirements-ray.txt")


def test_partial_summary_uses_the_trials_finished_for_every_arm(quick_runs, tmp_path):
    """Three trials planned; trials 0 and 1 finished (the 2-trial run's: the same jobs, see
    the resume test) and trial 2 for the first arm only: the summary reads trials 0 and 1."""
    import dataclasses
    import shutil
    root, _ = quick_runs
    sc = load(RESUME, quick=True)
    sc3 = dataclasses.replace(sc, trials=3)
    out = tmp_path / "partial"
    shutil.copytree(root / RESUME, out)
    (out / "summary.json").unlink()
    first = run(sc3, out, quick=True, limit=1, progress=False, partial=True)
    assert (first.ran, first.skipped, first.remaining) == (1, 4, 1)
    assert first.summary["partial"] is True
    assert first.summary["trials"] == 2 and first.summary["trials_planned"] == 3
    assert json.loads((out / "summary.json").read_text())["comparisons"] == json.loads(
        (root / RESUME / "summary.json").read_text())["comparisons"]


def test_report_collects_runs_and_keeps_hand_written_text(quick_runs, tmp_path):
    from transfer_tools.experiments import report
    root, _ = quick_runs
    doc = tmp_path / "docs" / "results.md"
    doc.parent.mkdir()
    doc.write_text(f"# Results\n\nhand-written intro\n\n{report.BEGIN}\nold\n{report.END}\n\n"
                   "## Notes\n\nhand-written notes\n")
    runs = [str(root / n) for n in scenario_names()]
    assert report.main(runs + ["--out", str(doc), "--img", str(tmp_path / "docs/img")]) == 0
    text = doc.read_text()
    assert "hand-written intro" in text and "hand-written notes" in text and "\nold\n" not in text
    for name in scenario_names():
        assert f"### {name} (quick smoke run: NOT a reproduction)" in text
        assert f"](img/{name}_quick.png)" in text
        assert (tmp_path / "docs/img" / f"{name}_quick.png").read_bytes().startswith(PNG_MAGIC)
    assert text.count("not assessed (quick run)") == sum(
        len(load(n).claims) for n in scenario_names())
    neat = text.split("### ort_value_policy")[1].split("###")[0]  # its quick variant: 3 episodes
    assert "champion played greedily for 3 episodes (the paper: 1,000)" in neat
    assert "champion played" not in text.split("### ort_task_transfer")[1].split("###")[0]
    assert report.main([str(tmp_path), "--out", str(doc)]) == 2  # not a finished run


def test_report_labels_a_sensitivity_run_as_such():
    """Arms without a source or method: "changed arm vs reference", and no "total" row (it
    would repeat "target"); a transfer scenario keeps both."""
    from transfer_tools.experiments.config import SCENARIO_DIR
    from transfer_tools.experiments.report import comparison_axes, comparison_label
    for path, label, axes in [
            (SCENARIO_DIR / "paper_scale" / "neat_elitism_episodes.yaml",
             "changed arm (T) vs reference (B)", ("target",)),
            (SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper_el10_ep25.yaml",
             "transfer (T) vs baseline (B)", ("target", "total"))]:
        cfg = to_dict(load(str(path)))
        arms = {a["name"]: a for a in cfg["arms"]}
        assert comparison_label(arms, cfg["comparisons"]) == label
        assert [comparison_axes(arms, c) for c in cfg["comparisons"]] == [axes]
