"""The paper's NEAT evaluation protocol (Scenario.champion_episodes): each generation's champion
played greedily on a game of its own, at the training hours when the generation ended."""

import dataclasses

import numpy as np
import pytest

from transfer_tools.experiments.config import from_dict
from transfer_tools.experiments.trials import arm_key, derive_seed, run_trial, trial_seed

SCENARIO = {
    "arms": [{"name": "neat", "target": {"representation": "neat", "hours": 0.04, "shared": True,
                                         "params": {"pop_size": 4, "episodes_per_genome": 1}}}],
    "comparisons": [], "trials": 1, "block_hours": 0.01, "champion_episodes": 2}


def test_champion_curve_points_and_training_untouched():
    sc = from_dict(SCENARIO, "champions")
    online = run_trial(dataclasses.replace(sc, champion_episodes=0), "neat", 0)
    champ = run_trial(sc, "neat", 0)
    info = champ.info
    assert info["curve"] == "champion" and info["champion_episodes"] == 2
    # the evaluation episodes are not training: the on-line run is the same episode for episode
    assert info["online_episodes"] == len(online.hold_time_s)
    assert info["online_mean_hold_s"] == pytest.approx(np.mean(online.hold_time_s), abs=1e-4)
    # one point per completed generation (4 one-episode genomes), at that episode's end hours
    n_gen = len(online.hold_time_s) // 4
    assert info["generations"] == n_gen >= 3
    np.testing.assert_allclose(champ.phase_hours, online.phase_hours[3::4][:n_gen])
    assert info["champion_eval_hours"] > 0
    assert all(h > 0 for h in champ.hold_time_s)


@pytest.mark.parametrize("offline", [0, 3])
def test_population_parallel_curve_has_a_point_for_every_generation(offline):
    """Population-parallel training reports once per generation, after advancing: the first
    generation's champion is evaluated too (it was dropped before), also after an offline
    start (ORT 2b, `offline` generations)."""
    from transfer_tools.experiments.trials import ChampionCurve
    from keeper_agents.neat_generations import train_generations
    from keeper_agents.representations import make_representation
    from keepaway_sim import TaskConfig
    task = TaskConfig()
    rep = make_representation("neat", task, {"pop_size": 4, "episodes_per_genome": 1}, seed=7)
    if offline:
        rep.evolve_offline(lambda policy: 1.0, offline)
        rep.forget_fitness()
    start = rep.generation
    curve = ChampionCurve(task, 2, 11, True, generation=start)
    res = train_generations(task, [rep], 0.03, seed=5, after_generation=curve)
    assert res.generations >= 2 and rep.generation == start + res.generations
    assert len(curve.hours) == res.generations  # one point per completed generation
    # at the end of each generation's last (4th) episode
    np.testing.assert_allclose(curve.hours, res.sim_hours[3::4][:res.generations])


def test_champion_point_is_the_generations_champion_played_greedily():
    """Replay the last point by hand: the champion after the last generation, 2 greedy episodes
    on the evaluation seed (target seed, 5, generation), here one after another on
    KeepawayGame (as the neat policy acts), against the trial's batched evaluation."""
    from keepaway_sim import KeepawayGame
    from keeper_agents.trainer import TrainConfig, train
    sc = from_dict(SCENARIO, "champions")
    champ = run_trial(sc, "neat", 0)
    tseed = derive_seed(trial_seed(sc.seed, 0), 2, arm_key("neat"))
    spec = sc.arms[0].target
    cfg = TrainConfig(representation="neat", hours=spec.hours, seed=tseed,
                      params=dict(spec.params), shared=True)
    rep = train(cfg).representations[0]
    assert rep.generation == champ.info["generations"]
    rep.explore = False  # acts with the champion
    holds = []
    for b in range(2):  # 2 episodes on 2 games: one episode each
        game = KeepawayGame(rep.task, seed=(tseed, 5, rep.generation, b))
        while True:
            res = game.step({k: rep.act(game.state(k)) for k in game.deciding_keepers()} or None)
            if res.done:
                holds.append(0.1 * res.cycle)
                break
    assert champ.hold_time_s[-1] == pytest.approx(np.mean(holds), rel=1e-12)


def test_champion_episodes_is_checked():
    with pytest.raises(ValueError, match="champion_episodes"):
        from_dict({**SCENARIO, "champion_episodes": -1}, "bad")
