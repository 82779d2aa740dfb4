"""Learning on the simulator: a few simulated hours beat the untrained learner (over seeds)."""

import numpy as np
from scipy import stats

from keeper_agents.trainer import TrainConfig, train

SEEDS = range(200, 205)


def test_cmac_keepers_improve_over_untrained_keepers():
    gains = []
    for seed in SEEDS:
        learned = train(TrainConfig(hours=3.0, seed=seed))
        late = learned.hold_time_s[learned.sim_hours > 2.5].mean()
        untrained = train(TrainConfig(hours=0.5, seed=seed, evaluate=True))
        gains.append(late - untrained.hold_time_s.mean())
    result = stats.ttest_1samp(gains, 0.0, alternative="greater")
    assert np.mean(gains) > 0.5 and result.pvalue < 0.05, (gains, result.pvalue)
