"""The in-process trainer and its CLI on the real simulator (tiny budgets)."""

import json

import numpy as np
import pytest

from keeper_agents.cli.train import main
from keeper_agents.curves import read_curve
from keepaway_sim.curve_stats import block_means, mean_ci
from keeper_agents.representations import load_representation
from keeper_agents.trainer import TrainConfig, train


def test_same_seed_same_curve_and_independent_keepers():
    a = train(TrainConfig(hours=0.05, seed=3))
    b = train(TrainConfig(hours=0.05, seed=3))
    c = train(TrainConfig(hours=0.05, seed=4))
    assert np.array_equal(a.hold_time_s, b.hold_time_s) and len(a.hold_time_s) > 5
    assert not np.array_equal(a.hold_time_s, c.hold_time_s)
    assert len({id(r) for r in a.representations}) == 3
    assert not np.array_equal(a.representations[0].weights, a.representations[1].weights)


def test_shared_learner_is_one_object_and_neat_counts_each_episode_once():
    r = train(TrainConfig(representation="neat", hours=0.05, shared=True,
                          params={"pop_size": 4, "episodes_per_genome": 1}))
    assert len(r.representations) == 1
    n = len(r.hold_time_s)
    assert r.representations[0].generation == n // 4


def test_cli_writes_curve_config_checkpoints_and_plot(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["-r", "rbf", "--hours", "0.05", "--seed", "1", "-p", "alpha=0.1",
                 "--out", str(out), "--quiet"]) == 0
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    hours, holds = read_curve(out / "curve.csv")
    assert summary["episodes"] == len(holds) > 5 and hours[-1] <= 0.05 + 1e-9
    assert np.all(np.diff(hours) > 0) and np.all(holds > 0)
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["params"]["alpha"] == 0.1 and cfg["params"]["sigma"] == 0.25  # resolved
    rep = load_representation(out / "checkpoints" / "keeper_2.npz")
    assert rep.name == "rbf" and rep.is_set.any()
    # continue from the checkpoints, without learning
    assert main(["--hours", "0.02", "--init-from", str(out / "checkpoints"), "--evaluate",
                 "--out", str(tmp_path / "eval"), "--quiet"]) == 0
    evaluated = json.loads((tmp_path / "eval" / "config.json").read_text())
    assert evaluated["representation"] == "rbf" and evaluated["params"]["alpha"] == 0.1
    assert main(["plot", f"rbf={out / 'curve.csv'}", "--out", str(tmp_path / "c.png"),
                 "--block-hours", "0.01", "--baseline", "hand=10"]) == 0
    assert (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"


def test_cli_rejects_bad_requests(tmp_path, capsys):
    assert main(["-r", "tiles", "--out", str(tmp_path)]) == 2
    assert "valid: ['cmac', 'cmac2d', 'neat', 'nn', 'rbf']" in capsys.readouterr().err
    assert main(["-p", "alfa=1", "--out", str(tmp_path)]) == 2
    assert "unknown parameter(s) ['alfa']" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["--init-from", str(tmp_path / "nothing"), "--out", str(tmp_path)])
    assert exc.value.code == 2 and "no such directory" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert main(["--init-from", str(tmp_path / "empty"), "--out", str(tmp_path / "o")]) == 2
    assert "no such checkpoint file" in capsys.readouterr().err


def test_block_statistics():
    hours = np.array([0.1, 0.4, 0.6, 1.7, 1.9, 2.3])  # 2.3 h: past the last block, dropped
    holds = np.array([1.0, 3.0, 5.0, 7.0, 9.0, 99.0])
    blocks = block_means(hours, holds, 0.5, 4)
    assert blocks[[0, 1, 3]].tolist() == [2.0, 5.0, 8.0] and np.isnan(blocks[2])
    s = mean_ci(np.array([[1.0, 2.0], [3.0, 2.0]]))
    assert s.mean.tolist() == [2.0, 2.0] and s.half_width[1] == 0.0
    assert s.half_width[0] == pytest.approx(12.706 * 1.0, rel=1e-3)  # t(0.975, 1) * sem
