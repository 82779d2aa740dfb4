"""A checkpoint's header is inside its digest and has the right shape (issue 13)."""
import json

import numpy as np
import pytest

from keeper_agents.checkpoint import CheckpointError, _digest, read_checkpoint
from keeper_agents.representations import load_representation, make_representation


def rewrite(src, dst, change, redigest=False):
    """Copy a checkpoint with its header changed (optionally with a matching new digest)."""
    with np.load(src) as z:
        arrays = {k: z[k] for k in z.files}
    meta = change(json.loads(arrays.pop("__meta__").tobytes()))
    if redigest:
        meta["digest"] = _digest(arrays, meta)
    np.savez(dst, __meta__=np.frombuffer(json.dumps(meta).encode(), np.uint8), **arrays)
    return dst


@pytest.fixture
def cmac_file(task, tmp_path):
    return make_representation("cmac", task, {"table_size": 4096}, 3).save(tmp_path / "c.npz")


@pytest.mark.parametrize("change", [
    lambda m: {**m, "name": "rbf"}, lambda m: {**m, "name": "cmac2d"},
    lambda m: {**m, "task": {**m["task"], "n_keepers": 4, "n_takers": 3}},
    lambda m: {**m, "params": {**m["params"], "alpha": 0.5}},
    lambda m: {**m, "seed": 4}, lambda m: {**m, "state": {}}],
    ids=["relabel-rbf", "relabel-cmac2d", "retask-4v3", "params", "seed", "state"])
def test_an_altered_header_fails_the_digest(cmac_file, tmp_path, change):
    bad = rewrite(cmac_file, tmp_path / "bad.npz", change)
    with pytest.raises(CheckpointError, match="altered"):
        load_representation(bad)
    assert load_representation(cmac_file).name == "cmac"


@pytest.mark.parametrize("change,message", [
    (lambda m: [m], "header is a JSON list"),
    (lambda m: "x", "header is a JSON str"),
])
def test_a_header_that_is_not_an_object_is_a_clear_error(cmac_file, tmp_path, change, message):
    with pytest.raises(CheckpointError, match=message):
        read_checkpoint(rewrite(cmac_file, tmp_path / "bad.npz", change))


@pytest.mark.parametrize("change,message", [
    (lambda m: {**m, "task": "3v2"}, "'task' must be a JSON object"),
    (lambda m: {**m, "task": {"n_keepers": "3", "n_takers": 2, "region_size_m": 20}},
     "n_keepers"),
    (lambda m: {**m, "task": {"bogus": 1}}, "is not a task"),
    (lambda m: {**m, "name": 5}, "'name' must be a JSON string"),
    (lambda m: {**m, "params": [1]}, "'params' must be a JSON object"),
    (lambda m: {**m, "params": {**m["params"], "alpha": -1}}, "alpha"),
    (lambda m: {**m, "seed": "0"}, "'seed' must be a JSON integer"),
])
def test_a_well_digested_header_of_the_wrong_shape_is_a_clear_error(cmac_file, tmp_path,
                                                                     change, message):
    """Even with a matching digest (a tool's bug, not corruption) the fields are checked."""
    bad = rewrite(cmac_file, tmp_path / "bad.npz", change, redigest=True)
    with pytest.raises(CheckpointError, match=message):
        load_representation(bad)


def test_version_1_files_with_the_header_outside_the_digest_are_refused(cmac_file, tmp_path):
    bad = rewrite(cmac_file, tmp_path / "v1.npz", lambda m: {**m, "version": 1})
    with pytest.raises(CheckpointError, match="version 1 is not supported"):
        load_representation(bad)


def test_no_temporary_file_is_left_when_saving_fails(task, tmp_path):
    rep = make_representation("cmac", task, {"table_size": 4096})
    (tmp_path / "ro").mkdir()
    target = tmp_path / "ro" / "x.npz"
    target.mkdir()  # a folder where the file should go: the rename fails
    with pytest.raises(OSError):
        rep.save(target)
    assert [p.name for p in (tmp_path / "ro").iterdir()] == ["x.npz"]
