"""Three cmac keeper processes learn over ROS in lockstep: hold time rises, as in-process."""
import json

import numpy as np
import pytest
from scipy import stats

from keeper_agents.trainer import TrainConfig, keeper_seeds, train
from keeper_agents.ros.keeper_node import KeeperConfig, build_actor_parts

pytestmark = [pytest.mark.ros, pytest.mark.slow]

# 36,000 cycles; with alpha 0.5 (default 0.125) in-process runs of seeds 0-3 all rise clearly
# within the hour (p < 1e-5), so the check does not hang on one lucky seed
SEED, HOURS, PARAMS = 1, 1.0, '{"alpha": 0.5}'


def test_keeper_seeds_are_the_trainers():
    seeds = [build_actor_parts(KeeperConfig(agent=f"keeper_{k}", seed=SEED))[2] for k in range(3)]
    assert seeds == keeper_seeds(SEED, 3)


def test_keepers_learn_over_ros(procs):
    procs.keepers("--representation", "cmac", "--params", PARAMS, "--seed", str(SEED))
    end = procs.sim("--seed", str(SEED), "--hours", str(HOURS), "--decision-timeout", "5").result(
        600)
    assert end["total_cycles"] == int(HOURS * 36000)
    holds = 0.1 * np.array(end["durations"])
    quarter = len(holds) // 4
    first, last = holds[:quarter], holds[-quarter:]
    assert last.mean() > first.mean()
    assert stats.mannwhitneyu(last, first, alternative="greater").pvalue < 0.01
    if set(end["defaulted"].values()) == {0}:  # nothing defaulted: the very same run
        ref = train(TrainConfig(representation="cmac", hours=HOURS, seed=SEED,
                                params=json.loads(PARAMS)))
        assert end["durations"] == [round(10 * h) for h in ref.hold_time_s]
