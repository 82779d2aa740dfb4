"""Smoke tests of the real entry points on tiny budgets."""
import pytest
from PIL import Image

from keepaway_sim.cli import benchmark, render


def test_render_cli_writes_gif_and_strip(tmp_path, capsys):
    rc = render.main(["--task", "3v2", "--seed", "1", "--max-cycles", "25", "--panels", "4",
                      "--out-dir", str(tmp_path)])
    assert rc == 0
    gif = tmp_path / "keepaway_3v2_hand_coded_seed1_ep0.gif"
    png = tmp_path / "keepaway_3v2_hand_coded_seed1_ep0.png"
    assert gif.exists() and png.exists()
    with Image.open(gif) as im:
        assert im.n_frames >= 2
    assert "episode 0" in capsys.readouterr().out


def test_render_cli_rejects_bad_task(capsys):
    with pytest.raises(SystemExit) as exc:
        render.main(["--task", "3x2", "--no-gif"])
    assert exc.value.code == 2
    assert "argument --task: task name must look like '3v2'" in capsys.readouterr().err


def test_benchmark_cli_prints_every_policy(capsys):
    assert benchmark.main(["--episodes", "20", "--task", "3v2"]) == 0
    out = capsys.readouterr().out
    for name in ("random", "always_hold", "hand_coded"):
        assert name in out
    with pytest.raises(SystemExit) as exc:
        benchmark.main(["--episodes", "1"])
    assert exc.value.code == 2


def test_benchmark_cli_physics_preset(capsys):
    assert benchmark.main(["--episodes", "20", "--policy", "hand_coded",
                           "--physics", "server19"]) == 0
    assert "server19" in capsys.readouterr().out
    assert benchmark.main(["--episodes", "20", "--physics", "server12"]) == 2
    assert "unknown physics preset 'server12'; valid: server19, v9" in capsys.readouterr().err


def test_render_cli_rejects_bad_physics(capsys):
    assert render.main(["--physics", "v8", "--no-gif"]) == 2
    assert "unknown physics preset" in capsys.readouterr().err
