"""Server-fidelity physics: kick noise (v9, v12+), movement noise (axis, polar), dash range,
server collisions, and the physics presets (selection, errors, determinism)."""

import math

import numpy as np
import pytest

from keepaway_sim import BatchedGames, KeepawayGame, ServerParams, TaskConfig
from keepaway_sim import layout as L
from keepaway_sim.params import PHYSICS_PRESETS, pack_params, physics_preset
from keepaway_sim.physics import CMD_DASH, CMD_KICK, apply_commands, move_all, resolve_collisions


def kick_once(params, ball, ball_vel, power, u, kick_dir=0.0):
    """Player 0 at the origin facing +x kicks; returns the ball's acceleration incl. noise."""
    pr = pack_params(TaskConfig(), params, noise=True)
    pos = np.zeros((2, 2))
    pos[1] = ball
    vel = np.zeros((2, 2))
    vel[1] = ball_vel
    body = np.zeros(1)
    acc = np.zeros((2, 2))
    ctype = np.array([CMD_KICK])
    noise = np.array([0.5] * 5 + list(u))  # kick noise of player 0 at offset 5
    apply_commands(pos, vel, body, acc, ctype, np.array([power]), np.array([kick_dir]), noise,
                   0, 1, pr, 5)
    return acc[1].copy()


def test_v9_kick_noise_is_uniform_per_axis_scaled_by_power():
    p = ServerParams(kick_rand=0.2, kick_noise="v9")
    base = kick_once(ServerParams(), (0.5, 0.0), (0.0, 0.0), 50.0, (0.5, 0.5))
    top = kick_once(p, (0.5, 0.0), (0.0, 0.0), 50.0, (1.0, 0.0))
    # max noise = kick_rand * power / max_power = 0.1 per axis, +0.1 in x and -0.1 in y
    assert top - base == pytest.approx((0.1, -0.1))


def test_v12_kick_noise_formula():
    p = physics_preset("server19")
    ball, bvel, power = (0.0, 0.6), (0.9, 0.0), 80.0
    base = kick_once(ServerParams(kick_rand=0.0, ball_speed_max=3.0), ball, bvel, power,
                     (0.5, 0.5))
    top = kick_once(p, ball, bvel, power, (1.0, 0.75))  # longest noise, direction +90 degrees
    gap = 0.6 - 0.385
    pos_rate = 0.5 + 0.25 * (0.5 + gap / 0.7)
    speed_rate = 0.5 + 0.5 * 0.9 / (3.0 * 0.94)
    max_rand = 0.1 * 0.8 * (pos_rate + speed_rate)
    assert top - base == pytest.approx((0.0, max_rand), abs=1e-12)
    half = kick_once(p, ball, bvel, power, (0.5, 0.5))  # half length, direction 0
    assert half - base == pytest.approx((0.5 * max_rand, 0.0), abs=1e-12)


def test_no_kick_noise_without_kick_rand_or_out_of_reach():
    assert np.all(kick_once(ServerParams(), (0.5, 0.0), (0, 0), 100.0, (1.0, 1.0))
                  == kick_once(ServerParams(), (0.5, 0.0), (0, 0), 100.0, (0.0, 0.0)))
    far = kick_once(physics_preset("server19"), (2.0, 0.0), (0, 0), 100.0, (1.0, 1.0))
    assert np.all(far == 0.0)


def move_ball(params, vel, u):
    """One motion step of a lone ball with velocity vel and movement uniforms u."""
    pr = pack_params(TaskConfig(), params, noise=True)
    pos = np.zeros((1, 2))
    v = np.array([vel], dtype=float)
    noise = np.array(list(u))
    move_all(pos, v, np.zeros((1, 2)), noise, 0, 0, pr)
    return pos[0] - np.array(vel)


def test_movement_noise_axis_and_polar():
    r = 0.05 * 2.0  # ball_rand * |v|
    assert move_ball(ServerParams(), (2.0, 0.0), (1.0, 0.0)) == pytest.approx((r, -r))
    polar = ServerParams(movement_noise="polar")
    assert move_ball(polar, (2.0, 0.0), (1.0, 0.75)) == pytest.approx((0.0, r))
    assert move_ball(polar, (2.0, 0.0), (0.5, 1.0)) == pytest.approx((-0.5 * r, 0.0))


def test_polar_noise_has_half_the_variance_of_axis_noise():
    u = np.random.default_rng(0).random((4000, 2))
    axis = np.array([move_ball(ServerParams(), (1.0, 0.0), x) for x in u])
    polar = np.array([move_ball(ServerParams(movement_noise="polar"), (1.0, 0.0), x) for x in u])
    ratio = axis.var(axis=0).sum() / polar.var(axis=0).sum()
    assert 1.8 < ratio < 2.2  # axis: 2 * r^2/3; polar: r^2/3


def dash_once(params, power):
    pr = pack_params(TaskConfig(), params, noise=False)
    pos, vel, acc = np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2))
    pos[1] = (5.0, 5.0)
    apply_commands(pos, vel, np.zeros(1), acc, np.array([CMD_DASH]), np.array([power]),
                   np.zeros(1), np.full(8, 0.5), 0, 1, pr)
    return acc[0].copy()


def test_dash_power_range_per_preset():
    assert dash_once(physics_preset("v9"), -50.0) == pytest.approx((-0.3, 0.0))
    assert dash_once(physics_preset("server19"), -50.0) == pytest.approx((0.0, 0.0))
    assert dash_once(physics_preset("server19"), 150.0) == pytest.approx((0.6, 0.0))


def test_collisions_move_both_objects_symmetrically():
    pr = pack_params(TaskConfig(), noise=False)
    pos = np.array([[0.0, 0.0], [0.2, 0.0]])
    vel = np.array([[0.0, 0.0], [-1.0, 0.0]])
    resolve_collisions(pos, vel, 1, pr)
    assert pos[0, 0] + pos[1, 0] == pytest.approx(0.2)  # the midpoint stays
    assert pos[1, 0] - pos[0, 0] == pytest.approx(0.385)
    assert vel[1] == pytest.approx((0.1, 0.0))


def test_object_in_two_overlaps_is_damped_once_and_overlaps_shrink():
    pr = pack_params(TaskConfig(), noise=False)
    # three players in a row 0.5 m apart (overlap needs < 0.6); the middle one overlaps both
    pos = np.array([[-0.5, 0.0], [0.0, 0.0], [0.5, 0.0], [8.0, 8.0]])
    vel = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    resolve_collisions(pos, vel, 3, pr)
    assert vel[1] == pytest.approx((-0.1, 0.0))  # not (-0.1)^2 = +0.01
    assert pos[1] == pytest.approx((0.0, 0.0))  # pushed both ways: stays at the mean
    # repeated passes (at most 10, as the server) leave at most a residual overlap of 1 mm;
    # a single pass would leave 0.05 m
    for i in range(3):
        for j in range(i + 1, 3):
            assert np.hypot(*(pos[i] - pos[j])) >= 0.599


def test_presets_registry_and_errors():
    assert set(PHYSICS_PRESETS) == {"v9", "server19"}
    assert physics_preset("v9") == ServerParams()
    s = physics_preset("server19")
    assert (s.ball_speed_max, s.player_speed_max, s.kick_rand, s.min_dash_power) == (
        3.0, 1.05, 0.1, 0.0)
    assert (s.kick_noise, s.movement_noise) == ("v12", "polar")
    with pytest.raises(ValueError, match="server19, v9"):
        physics_preset("v13")
    with pytest.raises(ValueError, match="unknown physics preset"):
        TaskConfig(physics="server12")
    with pytest.raises(ValueError, match="movement_noise"):
        ServerParams(movement_noise="gauss")
    assert TaskConfig.from_name("4v3", 25.0, "server19").physics == "server19"


def test_task_physics_reaches_the_game():
    g = KeepawayGame(TaskConfig(physics="server19"), seed=0)
    assert g.params == physics_preset("server19")
    assert g._pr[L.BALL_SPEED_MAX] == 3.0 and g._pr[L.MIN_DASH_POWER] == 0.0


def play(game, cycles):
    trace = []
    for _ in range(cycles):
        if game.done:
            game.reset()
        game.step({k: 1 for k in game.deciding_keepers()})
        trace.append(game.positions())
    return np.array(trace)


def test_server19_is_deterministic_and_differs_from_v9():
    a = play(KeepawayGame(TaskConfig(physics="server19"), seed=5), 300)
    b = play(KeepawayGame(TaskConfig(physics="server19"), seed=5), 300)
    c = play(KeepawayGame(TaskConfig(), seed=5), 300)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_batched_matches_per_cycle_under_server19():
    task = TaskConfig(physics="server19")
    games = BatchedGames(task, 3, seed=4, parallel=False)
    singles = [KeepawayGame(task, seed=(4, b)) for b in range(3)]
    for _ in range(250):
        games.step(None)
        for g in singles:
            if g.done:
                g.reset()
            g.step({})
            if g.done:
                g.reset()
        assert np.array_equal(games.positions(), np.array([g.positions() for g in singles]))


def test_each_cycle_consumes_a_fixed_noise_count():
    assert L.cycle_noise_size(3, 2) == 2 + 3 * 5 + 3 + 2 * 5
    assert L.kick_noise_offset(3, 2) == 2 + 3 * 5 + 3
    assert math.isclose(ServerParams().kickable_distance, 1.085)


def test_pettingzoo_env_takes_a_physics_preset():
    from keepaway_sim import parallel_env

    env = parallel_env(physics="server19", seed=1)
    env.reset()
    assert env.task.physics == "server19" and env.game.params == physics_preset("server19")
    with pytest.raises(ValueError, match="unknown physics preset"):
        parallel_env(physics="nope")


def test_trainer_and_scenarios_carry_the_preset():
    from keeper_agents.trainer import TrainConfig, make_task
    from transfer_tools.experiments.config import LearnerSpec, _check_learner

    assert make_task(TrainConfig(physics="server19")).physics == "server19"
    with pytest.raises(ValueError, match="arms.target.physics: unknown physics preset"):
        _check_learner(LearnerSpec("cmac", 1.0, physics="v10"), "arms.target")
