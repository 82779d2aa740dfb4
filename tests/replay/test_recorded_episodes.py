"""A recorded episode rendered from a bag's field markers: the frames are the game's positions."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from keepaway_sim import KeepawayGame, TaskConfig, make_policy
from keepaway_sim.cli.render import main as render_main
from transfer_tools.bag import BagError, BagWriter
from transfer_tools.replay.recorded_episodes import episode_frames, frame_spacing_cycles

MARKERS, EPISODES = "visualization_msgs/msg/MarkerArray", "keepaway_msgs/msg/EpisodeSummary"


def field(positions: np.ndarray, n: int, m: int, half: float, total: int) -> dict:
    """The simulator's MarkerArray (keepaway_sim/ros/field_markers.py) as a message dict."""
    stamp = {"sec": total // 10, "nanosec": total % 10 * 100_000_000}
    pts = lambda rows: [{"x": float(x), "y": float(y), "z": 0.0} for x, y in rows]  # noqa: E731
    region = [(-half, -half), (half, -half), (half, half), (-half, half), (-half, -half)]
    ball = positions[n + m]
    return {"markers": [
        {"header": {"stamp": stamp}, "ns": "region", "id": 0, "type": 4, "points": pts(region)},
        {"header": {"stamp": stamp}, "ns": "keepers", "id": 1, "type": 7,
         "points": pts(positions[:n])},
        {"header": {"stamp": stamp}, "ns": "takers", "id": 2, "type": 7,
         "points": pts(positions[n:n + m])},
        {"header": {"stamp": stamp}, "ns": "ball", "id": 3, "type": 2,
         "pose": {"position": {"x": float(ball[0]), "y": float(ball[1])}}}]}


@pytest.fixture(scope="module")
def game_bag(tmp_path_factory):
    """Three hand-coded episodes, markers every `every` cycles, as the simulator publishes."""
    path = tmp_path_factory.mktemp("bags") / "game.mcap"
    task = TaskConfig()
    game, policy = KeepawayGame(task, seed=2), make_policy("hand_coded", task, 0)
    snaps = {0: [], 1: [], 2: []}
    with BagWriter(path) as w:
        while game.episode < 3:
            res = game.step({k: policy(game.state(k)) for k in game.deciding_keepers()})
            total = game.total_cycles
            w.write("/keepaway/field", field(game.positions(), 3, 2, 10.0, total), total,
                    type_name=MARKERS)
            snaps[game.episode].append(game.snapshot())
            if res.done:
                w.write("/keepaway/episodes", {
                    "stamp": {"sec": total // 10, "nanosec": total % 10 * 100_000_000},
                    "episode": game.episode, "duration_cycles": game.cycle,
                    "end_reason": 2 if res.end_reason == "taken" else 1,
                    "total_cycles": total}, total, type_name=EPISODES)
                game.reset()
    return path, snaps


def test_frames_are_the_recorded_positions(game_bag):
    path, snaps = game_bag
    frames = episode_frames(path, 1)
    want = snaps[1]
    assert len(frames) == len(want) and frame_spacing_cycles(frames) == 1
    for f, s in zip(frames, want):
        for key in ("keepers", "takers", "ball"):
            np.testing.assert_array_equal(f[key], s[key])
        assert (f["episode"], f["cycle"], f["region_size_m"]) == (1, s["cycle"], 20.0)
        assert np.isnan(f["keeper_body"]).all()
    assert frames[-1]["done"] and frames[-1]["end_reason"] == want[-1]["end_reason"]
    assert not any(f["done"] for f in frames[:-1])


def test_render_cli_writes_gif_and_strip_from_a_bag(game_bag, tmp_path, capsys):
    path, snaps = game_bag
    ep = min(snaps, key=lambda e: len(snaps[e]))  # the shortest, to keep the test quick
    assert render_main([str(path), "--episode", str(ep), "--out-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert f"{len(snaps[ep])} frames, one per 1 cycle(s)" in out
    with Image.open(tmp_path / f"game_ep{ep}.gif") as gif:
        assert gif.n_frames == len(snaps[ep])
        assert gif.info["duration"] == 100  # real time: one 100 ms cycle per frame
    with Image.open(tmp_path / f"game_ep{ep}.png") as strip:
        assert strip.width > strip.height > 100


def test_render_errors_are_one_line(game_bag, tmp_path, capsys):
    path, _ = game_bag
    assert render_main([str(path), "--episode", "7", "--out-dir", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(
        f"render: error: {path}: no field markers of episode 7 (episodes 0..2 finished")
    assert render_main([str(tmp_path / "none.mcap"), "--out-dir", str(tmp_path)]) == 1
    assert capsys.readouterr().err == f"render: error: {tmp_path / 'none.mcap'}: no such bag " \
                                      "file\n"
    with pytest.raises(BagError, match="no field markers"):
        episode_frames(_experience_only_bag(tmp_path), 0)


def _experience_only_bag(tmp_path):
    path = tmp_path / "exp.mcap"
    with BagWriter(path) as w:
        w.write("/keepaway/keeper_0/experience", {"agent": "keeper_0"}, 1,
                type_name="keepaway_msgs/msg/Experience")
    return path
