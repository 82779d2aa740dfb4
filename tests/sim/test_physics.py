"""One cycle of each server command against hand-computed values (noise off)."""

import math

import numpy as np
import pytest

from keepaway_sim import layout as L
from keepaway_sim.params import ServerParams, pack_params
from keepaway_sim.physics import (CMD_DASH, CMD_KICK, CMD_TURN, apply_commands, move_all,
                                  resolve_collisions)
from keepaway_sim.task import TaskConfig


def one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr):
    p = body.shape[0]
    apply_commands(pos, vel, body, acc, ctype, c1, c2, noise, 0, p, pr)
    move_all(pos, vel, acc, noise, 0, p, pr)


def test_kick_power_rule_straight_ahead(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (0.5, 0.0)  # ball 0.5 m in front: gap to the body edge 0.5 - 0.385 = 0.115
    ctype[0], c1[0], c2[0] = CMD_KICK, 100.0, 0.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    eff = 100 * 0.027 * (1 - 0.25 * 0.0 / math.pi - 0.25 * 0.115 / 0.7)
    assert pos[1, 0] == pytest.approx(0.5 + eff)
    assert pos[1, 1] == pytest.approx(0.0)
    assert vel[1, 0] == pytest.approx(eff * 0.94)


def test_kick_power_rule_ball_to_the_side_and_kick_direction(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (0.0, 0.6)  # ball 90 degrees off the body direction, gap 0.215
    ctype[0], c1[0], c2[0] = CMD_KICK, 50.0, 30.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    eff = 50 * 0.027 * (1 - 0.25 * 0.5 - 0.25 * 0.215 / 0.7)
    th = math.radians(30)
    assert pos[1, 0] == pytest.approx(eff * math.cos(th))
    assert pos[1, 1] == pytest.approx(0.6 + eff * math.sin(th))


def test_kick_out_of_reach_does_nothing(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (1.2, 0.0)  # beyond the kickable distance 1.085
    ctype[0], c1[0] = CMD_KICK, 100.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert pos[1, 0] == 1.2 and vel[1, 0] == 0.0


def test_kick_power_is_clipped_to_100(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (0.385, 0.0)  # touching: gap 0, dir_diff 0 -> full rate 0.027
    ctype[0], c1[0] = CMD_KICK, 250.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert pos[1, 0] == pytest.approx(0.385 + 2.7)


def test_dash_accelerates_along_body_then_decays(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (5.0, 5.0)
    body[0] = math.pi / 2
    ctype[0], c1[0] = CMD_DASH, 50.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert pos[0, 0] == pytest.approx(0.0, abs=1e-12)
    assert pos[0, 1] == pytest.approx(50 * 0.006)
    assert vel[0, 1] == pytest.approx(50 * 0.006 * 0.4)


def test_player_speed_is_clipped(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (5.0, 5.0)
    vel[0] = (1.0, 0.0)
    ctype[0], c1[0] = CMD_DASH, 100.0  # 1.0 + 0.6 > 1.2
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert pos[0, 0] == pytest.approx(1.2)
    assert vel[0, 0] == pytest.approx(1.2 * 0.4)


def test_ball_acceleration_and_speed_are_clipped(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (-5.0, 0.0)
    acc[1] = (3.0, 0.0)  # above ball_accel_max 2.7
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert pos[1, 0] == pytest.approx(-5.0 + 2.7)
    vel[1] = (2.0, 0.0)
    acc[1] = (2.0, 0.0)  # 4.0 > ball_speed_max 2.7
    x = pos[1, 0]
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert pos[1, 0] == pytest.approx(x + 2.7)


def test_turn_with_inertia(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (5.0, 5.0)
    vel[0] = (0.2, 0.0)  # 60 / (1 + 5 * 0.2) = 30 degrees
    ctype[0], c1[0] = CMD_TURN, 60.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert body[0] == pytest.approx(math.radians(30.0))
    assert pos[0, 0] == pytest.approx(0.2)  # a turn does not stop the player moving


def test_turn_moment_is_clipped_at_rest(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (5.0, 5.0)
    ctype[0], c1[0] = CMD_TURN, 170.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert body[0] == pytest.approx(math.radians(170.0))
    ctype[0], c1[0] = CMD_TURN, 300.0  # clipped to 180: 170 + 180 = 350 = -10 degrees
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert body[0] == pytest.approx(math.radians(-10.0))


def test_ball_decay_without_commands(pr_quiet, world):
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[0] = (-5.0, -5.0)
    vel[1] = (1.0, -0.5)
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr_quiet)
    assert tuple(pos[1]) == pytest.approx((1.0, -0.5))
    assert tuple(vel[1]) == pytest.approx((0.94, -0.47))


def test_movement_noise_is_bounded_by_rand_times_speed(world):
    pr = pack_params(TaskConfig(), ServerParams(collisions=False), noise=True)
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[0] = (-5.0, -5.0)
    vel[1] = (2.0, 0.0)
    noise[:] = 1.0 - 1e-12  # ball noise at its upper bound: +0.05 * 2 per component
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr)
    assert tuple(pos[1]) == pytest.approx((2.1, 0.1))
    assert pr[L.BALL_RAND] == 0.05


def test_turn_noise_scales_the_moment(world):
    pr = pack_params(TaskConfig(), ServerParams(collisions=False), noise=True)
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (5.0, 5.0)
    noise[:] = 0.0  # turn noise at its lower bound: moment * (1 - 0.1)
    ctype[0], c1[0] = CMD_TURN, 100.0
    one_cycle(pos, vel, body, acc, ctype, c1, c2, noise, pr)
    assert body[0] == pytest.approx(math.radians(90.0))


def test_collision_separates_player_and_ball(world):
    pr = pack_params(TaskConfig(), ServerParams(), noise=False)
    pos, vel, body, acc, ctype, c1, c2, noise = world(1)
    pos[1] = (0.2, 0.0)
    vel[1] = (-1.0, 0.0)
    resolve_collisions(pos, vel, 1, pr)
    # both moved apart about the midpoint (0.1, 0) to the touching distance 0.385
    assert tuple(pos[1]) == pytest.approx((0.1 + 0.1925, 0.0))
    assert tuple(pos[0]) == pytest.approx((0.1 - 0.1925, 0.0))
    assert vel[1, 0] == pytest.approx(0.1)


def test_kickable_distance_default():
    assert ServerParams().kickable_distance == pytest.approx(1.085)
