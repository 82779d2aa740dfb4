"""Smoke tests of the real entry points on tiny budgets: collect, transfer, their errors."""
from __future__ import annotations

import numpy as np
import pytest

from keepaway_sim import TaskConfig
from keeper_agents.representations import load_representation, make_representation
from transfer_tools.cli.collect import main as collect_main
from transfer_tools.cli.transfer import main as transfer_main
from transfer_tools.experience.table import read_experience


@pytest.fixture(scope="module")
def hand_coded_bag(tmp_path_factory):
    path = tmp_path_factory.mktemp("bags") / "hand_coded.mcap"
    assert collect_main(["--policy", "hand_coded", "--tuples", "300", "--seed", "1",
                         "--out", str(path)]) == 0
    return path


def test_collect_writes_the_requested_tuples(hand_coded_bag):
    exp = read_experience(hand_coded_bag)
    assert len(exp) == 300 and exp.task == "3v2"
    assert set(exp.representation.tolist()) == {"hand_coded"}


def test_transfer_cli_reports_and_writes_a_loadable_checkpoint(tmp_path, hand_coded_bag,
                                                               capsys):
    out = tmp_path / "rbf.npz"
    code = transfer_main(["--method", "policy_to_value", "--bag", str(hand_coded_bag),
                          "--target", "rbf", "--target-params", '{"n_tilings": 8}',
                          "--params", '{"passes": 2}', "--agent", "keeper_0", "--quiet",
                          "--out", str(out)])
    assert code == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"read {hand_coded_bag}: ") and "from 1 agents (keeper_0)" in \
        lines[0] and "episodes" in lines[0]
    assert any(line.startswith("fit: policy_to_value: rbf trained on") and "heldout_rmse"
               in line for line in lines)
    rep = load_representation(out)
    assert rep.name == "rbf" and np.abs(rep.q_values(np.full(13, 5.0))).max() > 0


def test_transfer_cli_task_transfer_to_4v3(tmp_path, hand_coded_bag):
    out = tmp_path / "rbf4v3.npz"
    assert transfer_main(["--method", "task_and_representation", "--bag", str(hand_coded_bag),
                          "--target", "rbf", "--target-params", '{"n_tilings": 4}',
                          "--target-task", "4v3", "--params", '{"passes": 1}', "--quiet",
                          "--out", str(out)]) == 0
    assert load_representation(out).task == TaskConfig(4, 3)


def test_collect_from_checkpoint_and_complexify_cli(tmp_path, capsys):
    src = make_representation("cmac", TaskConfig(), {"n_tilings": 8, "table_size": 2 ** 16},
                              seed=0)
    rng = np.random.default_rng(0)
    for _ in range(200):
        src.update_toward(rng.uniform(0, 20, 13), int(rng.integers(3)), 50.0)
    ckpt = src.save(tmp_path / "cmac.npz")
    bag = tmp_path / "cmac.mcap"
    assert collect_main(["--checkpoint", str(ckpt), "--tuples", "100", "--agent", "keeper_0",
                         "--out", str(bag)]) == 0
    exp = read_experience(bag)
    assert exp.agents == ["keeper_0"] and np.isfinite(exp.q_values[exp.decisions]).all()
    out = tmp_path / "cmac2d.npz"
    assert transfer_main(["--method", "complexify", "--bag", str(bag), "--source", str(ckpt),
                          "--target", "cmac2d", "--target-params",
                          '{"n_tilings": 2, "table_size": 1048576}', "--out", str(out)]) == 0
    assert "weights_set" in capsys.readouterr().out
    target = load_representation(out)
    assert 0 < int(target.is_set.sum()) < target.is_set.size


@pytest.mark.parametrize("argv, message", [
    (["--method", "nope", "--target", "rbf"], "unknown transfer method 'nope'; valid:"),
    (["--method", "task", "--target", "rbf", "--bag", "missing.mcap"],
     "missing.mcap: no such bag file"),
    (["--method", "task", "--target", "rbf"], "method task needs --bag"),
    (["--method", "value_to_value", "--target", "zzz", "--bag", "BAG"],
     "unknown representation 'zzz'"),
    (["--method", "value_to_value", "--target", "rbf", "--bag", "BAG"],
     "needs recorded Q-values"),
    (["--method", "value_to_value", "--target", "rbf", "--bag", "BAG", "--agent", "keeper_7"],
     r"no experience of agent\(s\) \['keeper_7'\]"),
])
def test_transfer_cli_errors_are_one_line(tmp_path, hand_coded_bag, capsys, argv, message):
    argv = [str(hand_coded_bag) if a == "BAG" else a for a in argv]
    assert transfer_main(argv + ["--quiet", "--out", str(tmp_path / "x.npz")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("transfer: error: ") and err.count("\n") == 1
    assert __import__("re").search(message, err)
    assert not (tmp_path / "x.npz").exists()


def test_collect_cli_errors(tmp_path, capsys):
    assert collect_main(["--checkpoint", str(tmp_path / "none.npz"), "--out",
                         str(tmp_path / "o.mcap")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("collect: error: ") and "none.npz" in err and err.count("\n") == 1
