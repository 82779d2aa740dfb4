"""Perception: the server's quantisation, the see schedule, world models vs the truth, modes."""

import math

import numpy as np
import pytest

from keepaway_sim import BatchedGames, KeepawayGame, KeepawayParams, TaskConfig, layout as L
from keepaway_sim.perception import (change_fields, quant_deg, quant_dist, quantize, sees_late,
                                     sees_now, trunc_deg)
from keepaway_sim.state_vars import state_vector

DEG = math.pi / 180.0
SERVER = KeepawayParams(perception="server")


def test_distances_quantised_as_the_server_does():
    # Quantize(exp(Quantize(log(d + 1e-10), 0.1)), 0.1), worked by hand:
    # 10: log 2.3026 -> 2.3 -> exp 9.9742 -> 10.0; 3.37: 1.2149 -> 1.2 -> 3.3201 -> 3.3;
    # 25: 3.2189 -> 3.2 -> 24.5325 -> 24.5; landmarks with quantize_step_l 0.01:
    # 40: 3.6889 -> 3.69 -> 40.0448 -> 40.0
    assert quant_dist(10.0, 0.1) == pytest.approx(10.0)
    assert quant_dist(3.37, 0.1) == pytest.approx(3.3)
    assert quant_dist(25.0, 0.1) == pytest.approx(24.5)
    assert quant_dist(40.0, 0.01) == pytest.approx(40.0)
    assert quant_dist(0.5, 0.1) == pytest.approx(0.5)  # log -0.693 -> -0.7 -> 0.4966 -> 0.5


def test_directions_round_half_to_even_and_speed_direction_truncates():
    assert quant_deg(12.5 * DEG) == 12.0  # rint: ties to even
    assert quant_deg(13.5 * DEG) == 14.0
    assert quant_deg(-0.4 * DEG) == 0.0
    assert quant_deg(-179.6 * DEG) == -180.0
    assert trunc_deg(-12.7 * DEG) == -12.0  # sense_body: (int) truncation
    assert trunc_deg(12.7 * DEG) == 12.0
    assert quantize(0.456, 0.01) == pytest.approx(0.46)


def test_change_fields_as_the_server_computes_them():
    # object at (3, 4): d = 5, sent distance 5.0; relative velocity (1, 0):
    # dist_chg = 5.0 * Quantize(0.6 / 5, 0.02) = 0.6; dir_chg = Quantize(-0.16 rad in deg, 0.1)
    qd = quant_dist(5.0, 0.1)
    assert qd == pytest.approx(5.0)
    dchg, achg = change_fields(3.0, 4.0, 5.0, qd, 1.0, 0.0, False)
    assert dchg == pytest.approx(0.6)
    assert achg == pytest.approx(-9.2)
    dchg, achg = change_fields(3.0, 4.0, 5.0, qd, 1.0, 0.0, True)  # exact mode
    assert achg == pytest.approx(-0.16 / DEG)


def test_see_schedule_two_of_three_cycles_by_phase():
    # phase: cycles (mod 3) whose state it sees before deciding; phase 1 sees B's state late
    expected = {0: {0, 1}, 1: {0}, 2: {0, 2}, 3: {1, 2}}
    for phase, cycles in expected.items():
        assert {t for t in range(3) if sees_now(phase, t)} == cycles
        assert sum(sees_now(phase, t) or sees_late(phase, t) for t in range(300)) == 200
    assert [t for t in range(3) if sees_late(1, t)] == [1]


def _exact_game(seed=3):
    return KeepawayGame(TaskConfig(3, 2), seed=seed, behaviour=KeepawayParams(perception="exact"))


def _phases(game):
    return game._wm[4]


def test_exact_world_models_equal_the_truth_right_after_a_see():
    game = _exact_game()
    p = game.task.n_players
    checked = 0
    moved = 0.0
    for _ in range(400):
        game.step({k: 0 for k in game.deciding_keepers()})
        if game.done:
            game.reset()
            continue
        t = game.total_cycles
        snap = game.snapshot()
        pos = game.positions()
        vel = np.vstack([snap["keeper_vel"], snap["taker_vel"]])
        for a in range(p):
            wm = game.world_model(a)
            if sees_now(_phases(game)[a], t):
                assert np.allclose(wm["pos"], pos, atol=1e-9)
                assert np.allclose(wm["vel"][:p], vel, atol=1e-9)
                assert np.all(wm["conf"] == 1.0)
                checked += 1
            else:
                moved = max(moved, float(np.abs(wm["pos"] - pos).max()))
    assert checked > 400
    assert moved > 0.05  # between sees the prediction is not the truth


def test_server_world_models_err_within_the_quantisation():
    game = KeepawayGame(TaskConfig(3, 2), seed=4, behaviour=SERVER)
    p = game.task.n_players
    worst = 0.0
    any_error = 0.0
    for _ in range(300):
        game.step({k: 0 for k in game.deciding_keepers()})
        if game.done:
            game.reset()
            continue
        pos = game.positions()
        for a in range(p):
            if not sees_now(_phases(game)[a], game.total_cycles):
                continue
            wm = game.world_model(a)
            d = np.hypot(*(pos - pos[a]).T)
            err = np.hypot(*(wm["pos"] - pos).T)
            # distance: exp(+-0.05) and +-0.05 m; direction: +-0.5 deg, neck +-0.5 deg; plus the
            # agent's own position error (localised from the flags: placed from its estimate)
            bound = 0.052 * d + 0.05 + d * 1.0 * DEG + 1e-6 + err[a]
            bound[a] = 0.2  # its own: the test of the localisation below
            worst = max(worst, float(np.max(err - bound)))
            any_error = max(any_error, float(err.max()))
    assert worst <= 0.0
    assert any_error > 0.01  # quantisation is really applied


def test_state_variables_come_from_the_keepers_world_model():
    game = KeepawayGame(TaskConfig(3, 2), seed=5, behaviour=SERVER)
    differ = False
    for _ in range(200):
        for k in range(3):
            s = game.state(k)
            assert np.array_equal(s, state_vector(game.world_model(k)["pos"], k, 3, 2))
            differ |= not np.allclose(s, game.true_state(k))
        game.step({k: 1 for k in game.deciding_keepers()})
        if game.done:
            game.reset()
    assert differ


def test_full_state_mode_is_the_truth_and_draws_no_extra_noise():
    game = KeepawayGame(TaskConfig(3, 2), seed=6, behaviour=KeepawayParams(perception="full"))
    assert L.game_noise_sizes(3, 2, L.PERCEPTION_FULL) == (L.cycle_noise_size(3, 2),
                                                          L.reset_noise_size(3, 2))
    for _ in range(300):
        for k in range(3):
            assert np.array_equal(game.state(k), game.true_state(k))
        for a in range(5):
            assert np.array_equal(game.world_model(a)["pos"], game.positions())
        game.step({k: 2 for k in game.deciding_keepers()})
        if game.done:
            game.reset()


def test_server_perception_is_seeded_and_batched_equals_per_cycle():
    task = TaskConfig(3, 2)
    a = KeepawayGame(task, seed=(9, 1), behaviour=SERVER)
    b = KeepawayGame(task, seed=(9, 1), behaviour=SERVER)
    batch = BatchedGames(task, 2, seed=9, parallel=False, behaviour=SERVER)
    rng = np.random.default_rng(0)
    for _ in range(600):
        acts = {k: int(rng.integers(3)) for k in a.deciding_keepers()}
        assert a.deciding_keepers() == b.deciding_keepers()
        assert [int(k) for k in np.nonzero(batch.deciding()[1])[0]] == a.deciding_keepers()
        assert np.array_equal(batch.states()[1], np.array([a.state(k) for k in range(3)]))
        arr = np.full((2, 3), -1)
        for k, v in acts.items():
            arr[1, k] = v
        ra = a.step(acts)
        b.step(acts)
        batch.step(arr)
        assert np.array_equal(a.positions(), b.positions())
        assert np.array_equal(a.positions(), batch.positions()[1]) or ra.done
        if ra.done:
            a.reset()
            b.reset()


def test_see_phases_are_drawn_once_per_game():
    game = KeepawayGame(TaskConfig(3, 2), seed=11, behaviour=SERVER)
    phases = _phases(game).copy()
    assert set(phases) <= {0, 1, 2, 3}
    seen = set()
    for s in range(8):
        seen |= set(_phases(KeepawayGame(TaskConfig(3, 2), seed=s, behaviour=SERVER)))
    assert len(seen) > 1
    for _ in range(400):
        game.step({})
        if game.done:
            game.reset()
    assert game.episode >= 1
    assert np.array_equal(_phases(game), phases)


def test_unknown_perception_mode_is_rejected():
    with pytest.raises(ValueError, match="perception"):
        KeepawayParams(perception="telepathy")


def _all_views(wm, ist, acts, n, m, pr, ct, a1, a2):
    """Reference for keeper_commands / taker_commands with world models: every view computes
    every player's command (only = -1) and the viewer's is kept."""
    from keepaway_sim import behaviour as B

    wpos, wvel, wbody = wm[:3]
    ist0 = ist.copy()
    passer, target = ist0[L.PASSER], ist0[L.PASS_TARGET]
    last = np.empty(n, dtype=np.int64)
    for i in range(n):
        ist[:] = ist0
        c, b1, b2 = np.zeros(n + m, dtype=np.int64), np.zeros(n + m), np.zeros(n + m)
        B._keeper_commands_view(wpos[i], wvel[i], wbody[i], ist, acts, n, m, pr, c, b1, b2, -1)
        ct[i], a1[i], a2[i] = c[i], b1[i], b2[i]
        last[i] = ist[L.LAST_DEC + i]
        if ist[L.PASSER] == i and (ist0[L.PASSER] != i or ist[L.PASS_TARGET] != target):
            passer, target = i, ist[L.PASS_TARGET]
    ist[:] = ist0
    ist[L.LAST_DEC:L.LAST_DEC + n] = last
    ist[L.PASSER], ist[L.PASS_TARGET] = passer, target
    for j in range(n, n + m):
        c, b1, b2 = np.zeros(n + m, dtype=np.int64), np.zeros(n + m), np.zeros(n + m)
        B._taker_commands_view(wpos[j], wvel[j], wbody[j], n, m, pr, c, b1, b2, -1)
        ct[j], a1[j], a2[j] = c[j], b1[j], b2[j]


def test_each_view_computes_only_its_players_command_with_the_same_result():
    # the kernel runs only the viewer's logic in its own world model; running every player's
    # logic in every view and keeping the viewer's must give the same commands and bookkeeping
    from keepaway_sim import behaviour as B
    from keepaway_sim.policies import make_policy

    task = TaskConfig(4, 3, 20.0, "server19")  # 3 takers: the third marks
    game = KeepawayGame(task, seed=5, behaviour=SERVER)
    pol = make_policy("random", task, seed=5)
    n, m, pr = 4, 3, game._pr
    checked = passes = 0
    for _ in range(400):
        acts = np.full(n, -1, dtype=np.int64)
        for k in game.deciding_keepers():
            acts[k] = pol(game.state(k))
            passes += int(acts[k] > 0)
        got, want = [(game._ist.copy(), np.zeros(n + m, dtype=np.int64), np.zeros(n + m),
                      np.zeros(n + m)) for _ in range(2)]
        B.keeper_commands(*game._wm[:4], got[0], acts, n, m, pr, *got[1:])
        B.taker_commands(*game._wm[:4], n, m, pr, *got[1:])
        _all_views(game._wm, want[0], acts, n, m, pr, *want[1:])
        for g, w in zip(got, want):
            np.testing.assert_array_equal(g, w)
        checked += 1
        if game.step({k: int(acts[k]) for k in game.deciding_keepers()}).done:
            game.reset()
    assert checked == 400 and passes > 5


def _collision_scene(true_vel_x, wm_collision=True, mate_at=10.0):
    """Keeper 0 believed at (0, 0) moving 0.5 m/cycle along its body (0 rad), dashing 100 at a
    ball believed at (2, 0) rolling back at 1 m/cycle; sense_body then reports true_vel_x."""
    from keepaway_sim.params import pack_params
    from keepaway_sim.perception import make_world_model, sense_update

    task = TaskConfig(3, 2)
    pr = pack_params(task, keepaway=KeepawayParams(perception="exact", wm_collision=wm_collision))
    n, m = 3, 2
    p = n + m
    wpos, wvel, wbody, wconf, _, wloc = make_world_model(n, m)
    others = [(mate_at, 0.0), (-10.0, 10.0), (10.0, 10.0), (-10.0, -10.0)]
    for j, xy in enumerate(others, start=1):
        wpos[0, j] = xy
    wpos[0, p] = (2.0, 0.0)
    wvel[0, 0] = (0.5, 0.0)
    wvel[0, p] = (-1.0, 0.0)
    wconf[0, :] = 1.0
    pos = np.zeros((p + 1, 2))
    vel = np.zeros((p + 1, 2))
    vel[0] = (true_vel_x, 0.0)
    body = np.zeros(p)
    ctype = np.zeros(p, dtype=np.int64)
    ctype[0] = 1  # CMD_DASH
    carg1 = np.zeros(p)
    carg1[0] = 100.0
    sense_update(0, pos, vel, body, n, m, pr, wpos, wvel, wbody, wconf, wloc, ctype, carg1,
                 np.zeros(p), False, True)
    return wpos[0], wvel[0]


def test_world_model_detects_a_collision_with_the_ball_as_the_ut_players():
    # predicted: v = 0.5 + 100 * 0.006 = 1.1 -> x = 1.1, v = 0.44; ball rolls to (1.0, 0) at
    # -0.94. Sensed -0.04: reversed (sign), slower than 0.25 * 0.44, ball 0.1 m away -> a
    # collision with the ball (the closest player is 8.9 m away): the ball is put 0.2 m from
    # the agent towards where it was (0.9, 0) and bounces: -0.94 * -0.1 = 0.094
    wp, wv = _collision_scene(-0.04)
    assert wp[0] == pytest.approx((1.1, 0.0))
    assert wv[0] == pytest.approx((-0.04, 0.0))
    assert wp[5] == pytest.approx((0.9, 0.0))
    assert wv[5] == pytest.approx((0.094, 0.0))
    # without the UT detection: moved by the sensed speed / decay, the ball rolls on
    wp, wv = _collision_scene(-0.04, wm_collision=False)
    assert wp[0] == pytest.approx((-0.1, 0.0))
    assert wp[5] == pytest.approx((1.0, 0.0))
    assert wv[5] == pytest.approx((-0.94, 0.0))


def test_world_model_collision_needs_a_reversed_slow_agent_and_the_ball_closest():
    # sensed 0.44 forward as predicted: no collision, the ball rolls on
    wp, wv = _collision_scene(0.44)
    assert wp[0] == pytest.approx((1.1, 0.0))  # 0 + 0.44 / 0.4
    assert wv[5] == pytest.approx((-0.94, 0.0))
    # reversed, but a teammate believed 0.05 m away is closer than the ball (0.1 m): a
    # collision with a player; the agent takes the command's prediction, the ball rolls on
    wp, wv = _collision_scene(-0.04, mate_at=0.05)
    assert wp[0] == pytest.approx((1.1, 0.0))
    assert wp[5] == pytest.approx((1.0, 0.0))
    assert wv[5] == pytest.approx((-0.94, 0.0))


# ---- the agent's own position from the flags (KeepawayParams.wm_localisation) ----
def _loc_pr():
    from keepaway_sim.params import pack_params

    return pack_params(TaskConfig(3, 2, 20.0, "server19"), keepaway=SERVER)


def _loc_row(state=12345.0):
    from keepaway_sim import perception as P

    wl = np.zeros(P.LOC_SIZE)
    wl[P.LOC_RNG] = state
    return wl


def test_drand48_is_the_c_librarys_generator():
    # X' = (0x5DEECE66D X + 0xB) mod 2**48, value X' / 2**48, by hand from X = 0:
    # 11, then 25214903917 * 11 + 11 = 277363943098
    from keepaway_sim.perception import LOC_RNG, drand48

    wl = _loc_row(0.0)
    assert drand48(wl) == 11 / 2 ** 48
    assert drand48(wl) == 277363943098 / 2 ** 48
    assert wl[LOC_RNG] == 277363943098.0
    wl[LOC_RNG] = float(2 ** 48 - 1)  # wraps modulo 2**48
    assert 0.0 <= drand48(wl) < 1.0


def test_flag_distance_range_is_the_ut_inverse_quantisation():
    # getMinMaxDistQuantizeValue(4.2, 0.01, 0.1): min = exp(invQmin(log(invQmin(4.2, 0.1)),
    # 0.01)) = exp(invQmin(log 4.15 = 1.4231, 0.01) = 1.415) = 4.11653; max = exp(invQmax(
    # log 4.25 = 1.4469, 0.01) = 1.455) = 4.28453; the sent 4.2 comes from d in [4.158, 4.242)
    from keepaway_sim.perception import minmax_dist, quant_dist

    lo, hi = minmax_dist(4.2, 0.01)
    assert lo == pytest.approx(math.exp(1.415))
    assert hi == pytest.approx(math.exp(1.455))
    for d in (4.16, 4.2, 4.24):
        assert quant_dist(d, 0.01) == pytest.approx(4.2)
        assert lo < d < hi


def test_localisation_of_a_still_agent_stays_within_the_quantisation_bound():
    # agent truly at (3.2, -2.7) facing 0.31 rad (17.76 deg: the line gives 18); its particles
    # start 0.5 m off, so every one is rejected and they are re-drawn around the closest flag,
    # (f c) at (0, 0), 4.187 m away, sent as 4.2: range [4.1165, 4.2845] (test above) and 1 deg
    # either side of the perceived direction, which is itself within 1 deg of the truth, so a
    # survivor is at most (hi - lo) + hi * 2 deg = 0.168 + 0.150 m from the truth
    from keepaway_sim import perception as P

    pr = _loc_pr()
    x0, y0, face = 3.2, -2.7, 0.31
    neck_deg = 18
    wl = _loc_row()
    P.init_particles_at(wl, x0 + 0.5, y0)
    bound = (math.exp(1.455) - math.exp(1.415)) + math.exp(1.455) * 2.0 * DEG
    est = []
    for _ in range(5):
        x, y, ang = P.localise(wl, x0, y0, face, neck_deg, 0.0, 0.0, pr)
        assert math.hypot(x - x0, y - y0) <= bound
        assert abs(ang - face) < 1.0 * DEG  # the flags' mean direction, not a whole degree
        est.append((x, y, ang))
    assert est[0] != (x0, y0, face)  # the estimate is not the truth
    assert est[-1] == est[-2]  # nothing moves: every particle survives, nothing is re-drawn
    # particles at the truth stay there (no draw, no jitter)
    P.init_particles_at(wl, x0, y0)
    x, y, _ = P.localise(wl, x0, y0, face, neck_deg, 0.0, 0.0, pr)
    assert (x, y) == pytest.approx((x0, y0), abs=1e-12)


def test_localisation_moves_the_particles_by_the_sensed_velocity():
    # updateParticlesAgent: after sense_body + (vx, vy), after the see that replaced by
    # (vx, vy) / player_decay (0.4): particles at the truth moved 0.2 / 0.4 = 0.5 m in x
    from keepaway_sim import perception as P

    pr = _loc_pr()
    wl = _loc_row()
    P.init_particles_at(wl, 2.5, 1.0)
    P.move_particles(wl, 0.2, 0.0, True)
    assert wl[0] == pytest.approx(2.7)
    x, y, _ = P.localise(wl, 3.0, 1.0, 0.0, 0, 0.2, 0.0, pr)
    assert (x, y) == pytest.approx((3.0, 1.0), abs=1e-12)


def test_localisation_is_reproducible_for_a_seed_and_off_gives_the_true_position():
    task = TaskConfig(3, 2, 20.0, "server19")

    def run(seed, loc):
        game = KeepawayGame(task, seed=seed,
                            behaviour=KeepawayParams(perception="server", wm_localisation=loc))
        own = []
        for _ in range(150):
            game.step({k: 1 for k in game.deciding_keepers()})
            if game.done:
                game.reset()
            own.append(np.array([game.world_model(a)["pos"][a] for a in range(5)]))
            if not loc:
                for a in range(5):
                    if sees_now(_phases(game)[a], game.total_cycles):
                        assert np.array_equal(own[-1][a], game.positions()[a])
        return np.array(own), game.positions()

    a, _ = run(21, True)
    b, _ = run(21, True)
    assert np.array_equal(a, b)
    c, _ = run(22, True)
    assert not np.array_equal(a, c)
    off, _ = run(21, False)
    assert not np.array_equal(a, off)
