"""Save/load round trips and the rejection of corrupted, foreign or wrong-version files."""

import json
import zipfile

import numpy as np
import pytest

from keeper_agents.checkpoint import CheckpointError, _digest, read_checkpoint, write_checkpoint
from keeper_agents.representations import REGISTRY, load_representation, make_representation

FAST = {"neat": {"pop_size": 4, "episodes_per_genome": 2}, "cmac2d": {"n_tilings": 4},
        "nn": {"epsilon": 0.2}, "cmac": {"epsilon": 0.2}}


def trained(name, task, states):
    rep = make_representation(name, task, FAST.get(name), seed=11)
    a = rep.act(states[0])
    for i in range(1, 60):
        b = rep.act(states[i])
        rep.learn(states[i - 1], a, 2, states[i], b)
        a = b
        if i % 10 == 0:
            rep.learn(states[i], a, 1, None, None)
            rep.end_episode(20 + i)
    return rep


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_round_trip_gives_identical_q_values_and_actions(name, task, states, tmp_path):
    rep = trained(name, task, states)
    path = rep.save(tmp_path / f"{name}.npz")
    back = load_representation(path)
    assert type(back) is type(rep) and back.params == rep.params
    for s in states[100:140]:
        q, qb = rep.q_values(s), back.q_values(s)
        assert (q is None and qb is None) or np.array_equal(q, qb)
    # exploration draws continue identically too (the generator state is saved)
    assert [rep.act(s) for s in states[100:160]] == [back.act(s) for s in states[100:160]]


def test_header_records_name_params_and_task(task, states, tmp_path):
    path = trained("cmac", task, states).save(tmp_path / "c.npz")
    meta, arrays = read_checkpoint(path)
    assert meta["name"] == "cmac" and meta["version"] == 2
    assert meta["params"]["alpha"] == 0.125 and meta["task"]["n_takers"] == 2
    assert set(arrays) == {"weights", "is_set"}
    with zipfile.ZipFile(path) as z:  # no pickled objects anywhere
        assert all(n.endswith(".npy") for n in z.namelist())


def test_corrupted_file_is_rejected(task, states, tmp_path):
    path = trained("cmac", task, states).save(tmp_path / "c.npz")
    data = bytearray(path.read_bytes())
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(bytes(data[: len(data) // 2]))
    with pytest.raises(CheckpointError, match="corrupted or not a keepaway checkpoint"):
        load_representation(truncated)
    garbage = tmp_path / "garbage.npz"
    garbage.write_bytes(b"definitely not a zip file" * 10)
    with pytest.raises(CheckpointError, match="corrupted"):
        load_representation(garbage)


def test_altered_weights_fail_the_digest(tmp_path):
    path = write_checkpoint(tmp_path / "x.npz", {"name": "cmac"}, {"w": np.arange(5.0)})
    with np.load(path) as z:
        header = z["__meta__"]
    np.savez(tmp_path / "y.npz", __meta__=header, w=np.arange(5.0) + 1)  # same header, new data
    with pytest.raises(CheckpointError, match="digest mismatch"):
        read_checkpoint(tmp_path / "y.npz")


def test_wrong_version_and_foreign_files_are_rejected(task, states, tmp_path):
    path = trained("rbf", task, states).save(tmp_path / "r.npz")
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays.pop("__meta__").tobytes())
    meta["version"] = 99
    np.savez(tmp_path / "v99.npz", __meta__=np.frombuffer(json.dumps(meta).encode(), np.uint8),
             **arrays)
    with pytest.raises(CheckpointError, match="version 99 is not supported"):
        load_representation(tmp_path / "v99.npz")
    np.savez(tmp_path / "plain.npz", weights=np.zeros(3))
    with pytest.raises(CheckpointError, match="no __meta__ header"):
        load_representation(tmp_path / "plain.npz")
    with pytest.raises(CheckpointError, match="no such checkpoint"):
        load_representation(tmp_path / "missing.npz")


def test_task_mismatch_is_rejected(task, states, tmp_path):
    from keepaway_sim import TaskConfig
    path = trained("cmac", task, states).save(tmp_path / "c.npz")
    with pytest.raises(CheckpointError, match="saved for task"):
        load_representation(path, TaskConfig(4, 3))


def test_weights_from_another_tile_hash_are_rejected(task, states, tmp_path):
    path = trained("cmac", task, states).save(tmp_path / "c.npz")
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays.pop("__meta__").tobytes())
    meta["state"]["tile_hash"] = "fnv1a-per-action-0"
    meta["digest"] = _digest(arrays, meta)  # a well-formed file, only the hash differs
    np.savez(tmp_path / "old.npz", __meta__=np.frombuffer(json.dumps(meta).encode(), np.uint8),
             **arrays)
    with pytest.raises(CheckpointError, match="hashed with 'fnv1a-per-action-0'"):
        load_representation(tmp_path / "old.npz")
