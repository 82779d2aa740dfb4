"""Offline RT (Algorithms 2a-2d, policy->policy, task+representation) and the method registry."""
from __future__ import annotations

import json

import numpy as np
import pytest

from keepaway_sim import TaskConfig
from keeper_agents.representations import make_representation
from transfer_tools.errors import MappingError, TransferError
from transfer_tools.experience.table import ExperienceTable, from_messages
from transfer_tools.methods.mapping import default_mapping, load_mapping
from transfer_tools.methods.registry import METHODS, get_method, transfer
from transfer_tools.methods.policy_to_value import return_targets
from transfer_tools.methods.task_transfer import TaskTransferParams, mapped_examples
from transfer_tools.methods.value_fit import agreement, greedy_action

TASK = TaskConfig()


def table(states, actions, q=None, rep="cmac", n_keepers=3, n_takers=2) -> ExperienceTable:
    """Decisions only (one per episode, no terminal tuples) with optional Q-values."""
    n = len(states)
    q = np.full((n, n_keepers), np.nan) if q is None else q
    return ExperienceTable(
        agent=np.array(["keeper_0"] * n), episode=np.arange(n), cycle=np.zeros(n, np.int64),
        stamp_ns=np.arange(n), state=np.asarray(states, float), action=np.asarray(actions),
        reward=np.zeros(n, np.int64), terminal=np.zeros(n, bool), q_values=q,
        q_chosen=q[np.arange(n), actions], task=f"{n_keepers}v{n_takers}",
        num_keepers=n_keepers, num_takers=n_takers, region_size_m=20.0,
        representation=np.array([rep] * n))


def random_states(n: int, seed: int, n_vars: int = 13) -> np.ndarray:
    rng = np.random.default_rng(seed)
    s = rng.uniform(0.0, 20.0, (n, n_vars))
    s[:, -2:] = rng.uniform(0.0, 180.0, (n, 2))
    return s


def known_q(s: np.ndarray) -> np.ndarray:
    """An additive Q (cycles) that every value learner here can represent."""
    return np.stack([10 + 2 * s[:, 0] + s[:, 1 + a] + 0.1 * s[:, 11 + min(a, 1)]
                     for a in range(3)], axis=1)


# --- 2a ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name, params, n, passes, tolerance", [
    ("rbf", {"n_tilings": 8}, 1500, 10, 2.0),  # Q spans about 60 cycles (std 14)
    ("nn", {}, 600, 5, 4.0),
])
def test_2a_reproduces_a_known_q(name, params, n, passes, tolerance):
    s = random_states(n, seed=1)
    exp = table(s, np.random.default_rng(2).integers(0, 3, n), known_q(s))
    target = make_representation(name, TASK, params, seed=0)
    result = transfer("value_to_value", target, exp, params={"passes": passes})
    assert result.fit["heldout_rmse"] < tolerance < result.fit["heldout_rmse_before"]
    fresh = random_states(200, seed=3)
    pred = np.array([target.q_values(x) for x in fresh])
    assert np.sqrt(np.mean((pred - known_q(fresh)) ** 2)) < tolerance


def test_2a_needs_recorded_q_values():
    s = random_states(20, seed=1)
    with pytest.raises(TransferError, match="needs recorded Q-values"):
        transfer("value_to_value", make_representation("rbf", TASK, seed=0),
                 table(s, np.zeros(20, int)))


# --- 2b ---------------------------------------------------------------------------------------
def test_2b_population_reproduces_a_simple_policy():
    s = random_states(400, seed=4)
    actions = np.where(s[:, 0] < 10.0, 0, 2)  # hold near the centre, else pass to the farthest
    target = make_representation("neat", TASK, {"pop_size": 30}, seed=0)
    result = transfer("value_to_policy", target, table(s, actions, rep="rbf"),
                      params={"generations": 25})
    assert result.fit["heldout_agreement"] >= 0.8
    fresh = random_states(300, seed=5)
    champion = target.policy(target.champion())
    assert np.mean(champion(fresh) == np.where(fresh[:, 0] < 10.0, 0, 2)) >= 0.8


# --- 2c ---------------------------------------------------------------------------------------
def _episode(factor_rows=None) -> ExperienceTable:
    rows = [("keeper_0", 0, 0, 0, 0, False), ("keeper_0", 0, 3, 1, 3, False),
            ("keeper_0", 0, 10, 2, 7, False), ("keeper_0", 0, 14, -1, 4, True)]
    msgs = [dict(stamp=dict(sec=0, nanosec=c), agent=a, episode=e, cycle=c, task="3v2",
                 num_keepers=3, num_takers=2, region_size_m=20.0, representation="neat",
                 state=[] if t else [float(c)] * 13, action=act, reward=r, terminal=t,
                 q_values=[], q_chosen=float("nan")) for a, e, c, act, r, t in rows]
    return from_messages(msgs)


@pytest.mark.parametrize("factor", [0.9, 0.5])
def test_2c_targets_are_returns_and_the_factor_applies(factor):
    rows, q = return_targets(_episode(), factor)
    np.testing.assert_array_equal(rows, [0, 1, 2])
    expected = np.array([[14, 14 * factor, 14 * factor],
                         [11 * factor, 11, 11 * factor],
                         [4 * factor, 4 * factor, 4]])
    np.testing.assert_allclose(q, expected)


def test_2c_trains_a_value_learner_from_a_policy():
    s = random_states(300, seed=6)
    actions = np.where(s[:, 0] < 10.0, 0, 1)
    exp = table(s, actions, rep="neat")
    # one decision per episode: terminal tuple right after, reward = 20 + 2 * s0 cycles
    ret = np.round(20 + 2 * s[:, 0]).astype(int)
    term = table(np.full_like(s, np.nan), np.full(300, -1), rep="neat")
    joined = {}
    for f in ("agent", "episode", "cycle", "stamp_ns", "state", "action", "q_values",
              "q_chosen", "representation"):
        a, b = getattr(exp, f), getattr(term, f)
        joined[f] = np.stack([a, b], axis=1).reshape(-1, *a.shape[1:])
    joined["reward"] = np.stack([np.zeros(300, int), ret], axis=1).reshape(-1)
    joined["terminal"] = np.tile([False, True], 300)
    exp = ExperienceTable(**joined, task="3v2", num_keepers=3, num_takers=2, region_size_m=20.0)
    target = make_representation("rbf", TASK, {"n_tilings": 8}, seed=0)
    result = transfer("policy_to_value", target, exp, params={"passes": 10})
    assert result.fit["heldout_rmse"] < 0.25 * result.fit["heldout_rmse_before"]
    assert agreement(greedy_action(target), s, actions) > 0.9  # chosen > 0.9 x chosen


# --- 2d ---------------------------------------------------------------------------------------
REFERENCE_STATE_MAP = [0, 1, 2, 2, 3, 4, 4, 5, 6, 6, 7, 8, 8, 9, 10, 10, 11, 12, 12]


def test_2d_mapping_matches_the_reference_tables():
    m = default_mapping("3v2", "4v3")
    np.testing.assert_array_equal(m.state, REFERENCE_STATE_MAP)
    np.testing.assert_array_equal(m.action, [0, 1, 2, 2])
    # named 3v2 variables -> the 4v3 vector built with K4 as K3 and T3 as T2
    v = dict(c=1.0, k2=2.0, k3=3.0, t1=4.0, t2=5.0, k2c=6.0, k3c=7.0, t1c=8.0, t2c=9.0,
             k2t=10.0, k3t=11.0, a2=12.0, a3=13.0)
    s3 = np.array(list(v.values()))
    want = [v[k] for k in ("c", "k2", "k3", "k3", "t1", "t2", "t2", "k2c", "k3c", "k3c", "t1c",
                           "t2c", "t2c", "k2t", "k3t", "k3t", "a2", "a3", "a3")]
    np.testing.assert_array_equal(m.map_states(s3), want)


def test_2d_mapped_examples_train_the_matching_actions():
    s3 = random_states(4, seed=7)
    q3 = np.array([[1.0, 2.0, 3.0]] * 4)
    exp = table(s3, np.array([0, 1, 2, 2]), q3)
    target = make_representation("rbf", TaskConfig(4, 3), {"n_tilings": 4}, seed=0)
    m = default_mapping("3v2", "4v3")
    every = mapped_examples(exp, m, TaskTransferParams(all_actions=True))
    assert len(every) == 16
    np.testing.assert_array_equal(every.targets[:4], [1.0, 2.0, 3.0, 3.0])
    np.testing.assert_array_equal(every.states[0], s3[0][REFERENCE_STATE_MAP])
    chosen = mapped_examples(exp, m, TaskTransferParams())  # the default: the reference's rule
    assert chosen.actions.tolist() == [0, 1, 2, 3, 2, 3]  # Pass2 trains Pass2 and Pass3
    assert chosen.targets.tolist() == [1.0, 2.0, 3.0, 3.0, 3.0, 3.0]
    result = transfer("task", target, table(random_states(200, 8), np.zeros(200, int),
                                            known_q(random_states(200, 8)), rep="rbf"),
                      params={"passes": 5})
    assert result.fit["heldout_rmse"] < result.fit["heldout_rmse_before"]


@pytest.mark.parametrize("change, message", [
    (dict(state=REFERENCE_STATE_MAP[:-1]), "'state' has 18 entries, the target task needs 19"),
    (dict(action=[0, 1, 2]), "'action' has 3 entries, the target task needs 4"),
    (dict(action=[0, 1, 2, 3]), r"'action' entries \[3\] out of range 0..2"),
    (dict(state=REFERENCE_STATE_MAP[:-1] + [13]), r"'state' entries \[13\] out of range"),
    (dict(target_task="4x3"), "task name must look like"),
])
def test_2d_bad_mapping_file_is_rejected(tmp_path, change, message):
    data = json.loads(default_mapping.__globals__["MAPPINGS_DIR"].joinpath(
        "3v2_to_4v3.json").read_text())
    data.update(change)
    path = tmp_path / "bad_mapping.json"
    path.write_text(json.dumps(data))
    with pytest.raises(MappingError, match="bad_mapping.json: " + message):
        load_mapping(path)


def test_2d_mapping_of_other_tasks_is_rejected():
    exp = table(random_states(10, 1), np.zeros(10, int), known_q(random_states(10, 1)),
                rep="rbf")
    target = make_representation("rbf", TaskConfig(5, 4), {"n_tilings": 4}, seed=0)
    with pytest.raises(MappingError, match="no such mapping file; bundled mappings"):
        transfer("task", target, exp, params={"mapping": None})
    with pytest.raises(MappingError, match="mapping 3v2_to_4v3 is 3v2 -> 4v3, but"):
        transfer("task", target, exp, params={"mapping": "3v2_to_4v3"})


# --- future work: task + representation, policy -> policy -------------------------------------
def test_task_and_representation_at_once():
    s = random_states(300, seed=9)
    exp = table(s, np.zeros(300, int), known_q(s), rep="cmac")
    target = make_representation("rbf", TaskConfig(4, 3), {"n_tilings": 8}, seed=0)
    with pytest.raises(TransferError, match="use task_and_representation"):
        transfer("task", target, exp)
    result = transfer("task_and_representation", target, exp, params={"passes": 5})
    assert result.target.task.name == "4v3"
    assert result.fit["heldout_rmse"] < 0.3 * result.fit["heldout_rmse_before"]


def test_policy_to_policy_neat_to_neat():
    s = random_states(300, seed=10)
    actions = np.where(s[:, 1] < 10.0, 1, 0)
    target = make_representation("neat", TASK, {"pop_size": 30}, seed=1)
    result = transfer("policy_to_policy", target, table(s, actions, rep="neat"),
                      params={"generations": 20})
    assert result.fit["heldout_agreement"] >= 0.8


# --- registry ---------------------------------------------------------------------------------
def test_registry_rejects_unknown_names_listing_the_valid_ones():
    with pytest.raises(TransferError, match=r"unknown transfer method 'nope'; valid: "
                                            r"\['complexify', 'policy_to_policy'"):
        get_method("nope")
    assert {"complexify", "value_to_value", "value_to_policy", "policy_to_value", "task",
            "policy_to_policy", "task_and_representation"} == set(METHODS)
    assert all(m.algorithm for m in METHODS.values())


def test_registry_checks_targets_and_params():
    s = random_states(10, 1)
    exp = table(s, np.zeros(10, int), known_q(s))
    with pytest.raises(TransferError, match="needs a policy-search target .neat., got 'rbf'"):
        transfer("value_to_policy", make_representation("rbf", TASK, seed=0), exp)
    with pytest.raises(TransferError, match="needs a value-learning target"):
        transfer("policy_to_value", make_representation("neat", TASK, {"pop_size": 4}), exp)
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['pases'\]"):
        transfer("value_to_value", make_representation("rbf", TASK, seed=0), exp,
                 params={"pases": 3})
    with pytest.raises(TransferError, match="needs recorded experience"):
        transfer("policy_to_value", make_representation("rbf", TASK, seed=0))
    with pytest.raises(TransferError, match="needs the source representation"):
        transfer("complexify", make_representation("cmac2d", TASK, seed=0), exp)
