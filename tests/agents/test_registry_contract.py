"""Registry errors and the learner contract, checked the same way for every representation."""

import numpy as np
import pytest

from keeper_agents.representations import REGISTRY, Representation, make_representation
from keeper_agents.representations.cmac import CmacParams

FAST = {"neat": {"pop_size": 4, "episodes_per_genome": 1}, "cmac2d": {"n_tilings": 4}}


def test_unknown_name_lists_the_valid_ones(task):
    with pytest.raises(ValueError, match=r"unknown representation 'tiles'.*'cmac'.*'rbf'"):
        make_representation("tiles", task)


def test_unknown_parameter_lists_the_valid_keys(task):
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['alfa'\].*'alpha'"):
        make_representation("cmac", task, {"alfa": 0.1})


def test_params_from_mapping_instance_or_class(task):
    assert make_representation("cmac", task, {"alpha": 0.2}).params.alpha == 0.2
    assert make_representation("cmac", task, CmacParams(n_tilings=8)).params.n_tilings == 8
    assert make_representation(REGISTRY["rbf"], task).name == "rbf"
    with pytest.raises(ValueError, match="tile_widths needs 13 positive widths"):
        make_representation("cmac", task, {"tile_widths": [1.0, 2.0]})
    with pytest.raises(ValueError, match="pairs must be distinct"):
        make_representation("cmac2d", task, {"pairs": [[0, 0]]})


def test_published_defaults():
    p = CmacParams()
    assert (p.n_tilings, p.table_size, p.alpha, p.lambda_, p.epsilon) == \
        (32, 2 ** 20, 0.125, 0.0, 0.01)


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_contract(name, task, states):
    rep = make_representation(name, task, FAST.get(name), seed=5)
    assert isinstance(rep, Representation) and rep.name == name
    actions = [rep.act(s) for s in states[:20]]
    assert all(isinstance(a, int) and 0 <= a < task.n_actions for a in actions)
    q = rep.q_values(states[0])
    assert q is None or (q.shape == (task.n_actions,) and np.all(np.isfinite(q)))
    for i in range(19):
        rep.learn(states[i], actions[i], 3, states[i + 1], actions[i + 1])
    rep.learn(states[19], actions[19], 2, None, None)
    rep.end_episode(40)
    twin = make_representation(name, task, FAST.get(name), seed=5)
    assert [twin.act(s) for s in states[:20]] == actions  # same seed, same behaviour
    with pytest.raises(ValueError, match="unknown parameter"):
        make_representation(name, task, {"no_such_key": 1})


def test_importing_the_keeper_stack_does_not_load_torch():
    import subprocess
    import sys
    code = ("import sys, keeper_agents.representations, keeper_agents.smdp_keeper, "
            "keeper_agents.trainer; print('torch' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_nn_loads_on_first_use(task):
    assert REGISTRY["nn"].__module__ == "keeper_agents.representations.nn"
    assert make_representation("nn", task).name == "nn"
