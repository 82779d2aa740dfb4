"""PettingZoo ParallelEnv: the conformance test and the SMDP reward bookkeeping."""

import warnings

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

from keepaway_sim import TaskConfig
from keepaway_sim.env import parallel_env


@pytest.mark.parametrize("task", [TaskConfig(3, 2), TaskConfig(4, 3)])
def test_parallel_api(task):
    env = parallel_env(task=task, seed=0)
    assert env.metadata["name"] == f"keepaway_{task.name}_v0"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(env, num_cycles=1000)


def test_rewards_sum_to_cycles_from_first_decision_to_end():
    env = parallel_env(seed=3)
    for _ in range(5):
        obs, infos = env.reset()
        assert any(i["deciding"] for i in infos.values())
        first = {a: None for a in env.possible_agents}
        totals = dict.fromkeys(env.possible_agents, 0.0)
        while env.agents:
            for a, info in infos.items():
                if info["deciding"] and first[a] is None:
                    first[a] = info["cycle"]
            acts = {a: int(env.action_space(a).sample()) for a in env.agents}
            obs, rew, term, trunc, infos = env.step(acts)
            for a, r in rew.items():
                totals[a] += r
        assert all(term.values())
        end = env.game.cycle
        for a in env.possible_agents:
            assert totals[a] == (0 if first[a] is None else end - first[a])
        assert obs["keeper_0"].shape == (13,)


def test_truncation_and_render():
    env = parallel_env(seed=0, max_cycles=5, render_mode="rgb_array")
    env.reset()
    while env.agents:
        obs, rew, term, trunc, infos = env.step({a: 0 for a in env.agents})
    assert env.game.cycle <= 5 and (all(trunc.values()) or all(term.values()))
    img = env.render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8
    with pytest.raises(ValueError, match="render_mode must be None or 'rgb_array'"):
        parallel_env(render_mode="human")
