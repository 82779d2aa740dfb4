"""benchmarks/policy_value_fit.py: its agreement measure reads what the Q values say, and a
trial is reproducible and records what the experiment runner's trial records."""

import numpy as np
import pytest
from benchmark_script import load_benchmark, runner_trial


@pytest.fixture(scope="module")
def pvf():
    return load_benchmark("policy_value_fit")


class TableQ:
    """A stand-in value learner: Q(s) is row s[0] of a table."""

    def __init__(self, table):
        self.table = np.asarray(table, dtype=float)

    def q_values(self, state):
        return self.table[int(state[0])]


def test_agreement_and_margins_follow_the_q_values(pvf):
    rep = TableQ([[3.0, 1.0, 2.0], [0.0, 5.0, 4.5], [1.0, 1.0, 7.0]])
    states = np.array([[0.0], [1.0], [2.0], [0.0]])
    m = pvf.fit_agreement(rep, states, np.array([0, 2, 2, 1]))
    assert m["greedy_is_recorded"] == 0.5  # states 0 and 2 agree; 1 and the second 0 do not
    assert m["median_margin"] == pytest.approx(np.median([1.0, -0.5, 6.0, -2.0]))
    assert m["median_q_recorded"] == pytest.approx(np.median([3.0, 4.5, 7.0, 1.0]))
    with pytest.raises(ValueError, match="not all finite"):
        pvf.fit_agreement(TableQ([[np.nan, 1.0, 0.0]]), states[:1], np.array([0]))


def test_a_quick_trial_is_reproducible_and_the_runners(pvf):
    a = pvf.run_trial(str(pvf.DEFAULT), 0, episodes=5, quick=True)
    assert a == pvf.run_trial(str(pvf.DEFAULT), 0, episodes=5, quick=True)
    runner, recorded = runner_trial(str(pvf.DEFAULT), "policy_to_value")
    assert a["source_episodes"] == len(recorded) > 0
    assert a["source_greedy_hold_s"] == float(np.mean(recorded))
    assert a["fit_train_rmse"] == runner.info["transfer_train_rmse"]
    assert 0.0 <= a["fit"]["greedy_is_recorded"] <= 1.0 and 0.0 <= a["recorded_hold_share"] <= 1.0
    assert a["target_greedy_hold_s"] > 0 and a["return_mean"] > 0 and a["decisions"] > 0


def test_the_synthetic_fit_is_reproducible_and_scale_free(pvf):
    """Same seed, same shares; the fit is linear in its targets, so the mean return does not
    change which action is greedy."""
    a = pvf.synthetic_fit(45.0, n=600, passes=1, seed=3)
    assert a == pvf.synthetic_fit(45.0, n=600, passes=1, seed=3)
    b = pvf.synthetic_fit(157.0, n=600, passes=1, seed=3)
    assert (a["greedy_hold_share"], a["greedy_is_recorded"]) \
        == (b["greedy_hold_share"], b["greedy_is_recorded"])
    assert 0.0 <= a["greedy_hold_share"] <= 1.0 and a["hold_share"] == 0.78
