"""Behaviour pinned on fixed seeds: training curves, collected experience (table and bag) and
one experiment trial, as sha256 digests of the numbers they produce, recorded before the
refactor of issue 16 (one episode driver, transfer_tools by concern, one validator).

A digest changes when any produced number changes: these tests fail on any change of
behaviour. Re-record one only for an intended change of behaviour, and say so in the commit.
"""
from __future__ import annotations

import hashlib

import numpy as np
import pytest

from keepaway_sim import TaskConfig

# recorded at commit 78cf1e7 (before the issue-16 moves)
EXPECTED = {
    "cmac_curve": "1f570e349399bc44644c4d861c65d2da1a256b07de25293631130254cf80dc2d",
    "neat_shared_curve": "f5c1917fbbe3e7ad7869d311c1154faec88eafae1ec1204b92ce5bc80bfc4c77",
    "hand_coded_collect": "fad906667df8772b79613aacec5b829671646a5688a96779097cddc7b0be63fc",
    "cmac_collect": "5365a2d61a5b5e82f6d075d7b19491a915a9b62de31f1a895b5314e4573c9e91",
    "cmac_collect_bag": "c31faeff1cc0e4940e0dc83cdabd774a0d6d4f7a6eff206945362fd6901c0bc5",
    "trial_curve": "362b059d70a68d6c8d58d518f3373cf2c522e9bf29caa7da4d65a1e0b22f1aab",
}


def digest(*arrays) -> str:
    """sha256 of the arrays' dtypes, shapes and bytes, in order."""
    h = hashlib.sha256()
    for a in arrays:
        a = np.ascontiguousarray(a)
        if a.dtype.kind == "U":
            a = np.array([s.encode() for s in a.ravel()], dtype=object)
            h.update(b"|".join(a.tolist()))
            continue
        h.update(f"{a.dtype.str}{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def table_digest(t) -> str:
    """The deterministic content of an ExperienceTable (every column, and the task)."""
    meta = np.array([t.task, str(t.num_keepers), str(t.num_takers), repr(t.region_size_m)])
    return digest(t.agent, t.episode, t.cycle, t.stamp_ns, t.state, t.action, t.reward,
                  t.terminal, t.q_values, t.q_chosen, t.representation, meta)


def check(name: str, got: str, shown) -> None:
    got = hashlib.sha256(got.encode()).hexdigest() if len(got) > 64 else got
    assert got == EXPECTED[name], f"{name}: digest {got} (first values {shown}) differs from " \
                                  f"the one recorded before the change"


@pytest.fixture(scope="module")
def cmac_run():
    from keeper_agents.trainer import TrainConfig, train
    return train(TrainConfig(representation="cmac", task="3v2", hours=0.05, seed=3))


def test_cmac_training_curve(cmac_run):
    res = cmac_run
    check("cmac_curve", digest(res.sim_hours, res.hold_time_s, np.array([res.total_cycles])),
          res.hold_time_s[:5])


def test_neat_shared_generations_curve():
    from keeper_agents.trainer import TrainConfig, train
    res = train(TrainConfig(representation="neat", task="3v2", hours=0.02, seed=1, shared=True,
                            population_parallel=True,
                            params={"pop_size": 4, "episodes_per_genome": 1}))
    assert res.representations[0].generation >= 2
    check("neat_shared_curve",
          digest(res.sim_hours, res.hold_time_s, np.array([res.total_cycles,
                                                           res.representations[0].generation])),
          res.hold_time_s[:5])


def test_hand_coded_collect():
    from transfer_tools.experience.collect import FixedPolicy, play
    task = TaskConfig()
    res = play(task, [FixedPolicy(task, "hand_coded", 0)], seed=4, rows=150, record=True)
    check("hand_coded_collect", digest(res.hold_time_s, np.array([res.total_cycles])) +
          table_digest(res.experience), res.hold_time_s[:5])


def test_cmac_collect_and_bag(cmac_run, tmp_path):
    from transfer_tools.bag import BagReader
    from transfer_tools.experience.table import read_experience, write_experience
    from transfer_tools.experience.collect import play
    task = TaskConfig()
    reps = cmac_run.representations
    for r in reps:
        r.explore = False
    res = play(task, reps, seed=5, rows=200, record=True, record_agents=["keeper_0",
                                                                          "keeper_2"])
    check("cmac_collect", digest(res.hold_time_s, np.array([res.total_cycles])) +
          table_digest(res.experience), res.experience.q_chosen[:5])
    bag = tmp_path / "exp"
    write_experience(bag, res.experience)
    h = hashlib.sha256()
    for m in BagReader(bag).messages(decode=False):
        h.update(f"{m.topic}|{m.type_name}|{m.log_time_ns}|{m.publish_time_ns}|".encode())
        h.update(m.data)
    check("cmac_collect_bag", h.hexdigest() + table_digest(read_experience(bag)), bag)


def test_experiment_trial_curve():
    from transfer_tools.experiments.config import from_dict
    from transfer_tools.experiments.trials import run_trial
    sc = from_dict({
        "name": "fixture", "description": "pinned trial", "trials": 1, "seed": 7,
        "block_hours": 0.01, "threshold_s": 5.0, "alpha": 0.05,
        "arms": [{"name": "cmac_to_rbf",
                  "source": {"representation": "cmac", "task": "3v2", "hours": 0.02},
                  "collect": {"tuples": 120, "learning": False},
                  "method": "value_to_value", "method_params": {"passes": 1, "holdout": 0.0},
                  "target": {"representation": "rbf", "task": "3v2", "hours": 0.02}},
                 {"name": "rbf",
                  "target": {"representation": "rbf", "task": "3v2", "hours": 0.02}}],
        "comparisons": [{"transfer": "cmac_to_rbf", "baseline": "rbf"}],
        "claims": []}, "fixture")
    res = run_trial(sc, "cmac_to_rbf", 0)
    timing = ("wall", "offline_s")  # wall-clock seconds, not behaviour
    info = {k: v for k, v in res.info.items() if not any(t in k for t in timing)}
    check("trial_curve", digest(np.array(res.phase), res.phase_hours, res.total_hours,
                                res.hold_time_s, np.array([res.offset_hours, res.seed]),
                                np.array([repr(sorted(info.items()))])), res.hold_time_s[:5])
