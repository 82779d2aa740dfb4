"""Scenario configs: the shipped files load; bad input fails naming the field and what is valid."""

import copy

import pytest
import yaml

from transfer_tools.experiments import cli
from transfer_tools.experiments.config import (SCENARIO_DIR, from_dict, load, scenario_names,
                                               to_dict)

PAPER = ["complexification", "ort_policy_value", "ort_task_transfer", "ort_value_policy",
         "ort_value_value"]


def base() -> dict:
    return yaml.safe_load((SCENARIO_DIR / "ort_task_transfer.yaml").read_text())


def test_every_paper_scenario_ships():
    assert scenario_names() == PAPER


@pytest.mark.parametrize("name", PAPER)
def test_scenario_and_its_quick_variant_load(name):
    full, quick = load(name), load(name, quick=True)
    assert full.trials == 10 and quick.trials < full.trials
    for f, q in zip(full.arms, quick.arms):
        assert f.name == q.name and q.target.hours < f.target.hours
    resolved = to_dict(full)
    assert "quick" not in resolved
    assert all(a["target"]["params"] for a in resolved["arms"])  # defaults filled in


def test_paper_settings_where_our_copy_states_them():
    vp = {a.name: a for a in load("ort_value_policy").arms}["rbf_to_neat"]
    assert (vp.source.representation, vp.source.hours, vp.collect.tuples) == ("rbf", 20.0, 1000)
    assert vp.method_params == {"generations": 100, "holdout": 0.0}
    tt = {a.name: a for a in load("ort_task_transfer").arms}["rbf3v2_to_rbf4v3"]
    assert (tt.collect.tuples, tt.method_params["passes"], tt.target.task) == (20000, 5, "4v3")
    pv = {a.name: a for a in load("ort_policy_value").arms}["neat_to_rbf"]
    assert pv.method_params["factor"] == 0.9


def test_the_paper_scale_neat_scenario_has_the_papers_horizons():
    """Not shipped by name (too long for this machine) but loadable by path, as users run it."""
    path = SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper.yaml"
    sc = load(str(path))
    arms = {a.name: a for a in sc.arms}
    assert (arms["rbf_to_neat"].target.hours, arms["neat"].target.hours) == (500.0, 1000.0)
    assert sc.champion_episodes == 1000 and sc.threshold_s == 14.0
    papers = {c.metric: c.paper for c in sc.claims}
    assert papers["baseline_threshold_h"] == 700.0 and papers["best_block_s"] == 15.0
    shipped = load("ort_value_policy")
    assert {c.metric for c in shipped.claims} == set(papers)  # the same claims, shorter run


def test_the_episodes_per_genome_sensitivity_run_differs_only_in_that():
    """Its two arms are the paper-scale NEAT baseline with 5 and 25 episodes per genome."""
    sc = load(str(SCENARIO_DIR / "paper_scale" / "neat_episodes_per_genome.yaml"))
    a, b = (to_dict(sc)["arms"][i]["target"] for i in (0, 1))
    paper = load(str(SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper.yaml"))
    baseline = {x["name"]: x for x in to_dict(paper)["arms"]}["neat"]["target"]
    assert baseline == dict(b, hours=1000.0)  # the 5-episode arm is the paper-scale baseline
    assert (a["params"].pop("episodes_per_genome"), b["params"].pop("episodes_per_genome")) \
        == (25, 5)
    assert a == b and a["hours"] == 300.0 and a["population_parallel"]
    assert sc.champion_episodes == 200 and not sc.claims


def test_the_elitism_sensitivity_run_differs_from_the_baseline_only_in_that():
    """Its arms: the paper-scale NEAT baseline (300 h) and the same with elitism 10 and 25
    episodes per genome."""
    sc = load(str(SCENARIO_DIR / "paper_scale" / "neat_elitism_episodes.yaml"))
    a, b = (to_dict(sc)["arms"][i]["target"] for i in (0, 1))
    paper = load(str(SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper.yaml"))
    baseline = {x["name"]: x for x in to_dict(paper)["arms"]}["neat"]["target"]
    assert baseline == dict(b, hours=1000.0)
    assert (a["params"].pop("episodes_per_genome"), a["params"].pop("elitism")) == (25, 10)
    assert (b["params"].pop("episodes_per_genome"), b["params"].pop("elitism")) == (5, 2)
    assert a == b and a["hours"] == 300.0 and a["population_parallel"]
    assert sc.champion_episodes == 200 and not sc.claims


def test_the_paper_scale_scenario_with_elitism_10_differs_only_in_neats_settings():
    """ort_value_policy_paper with elitism 10 and 25 episodes per genome in both arms: the same
    horizons, protocol and claims."""
    sc = load(str(SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper_el10_ep25.yaml"))
    paper = load(str(SCENARIO_DIR / "paper_scale" / "ort_value_policy_paper.yaml"))
    ours, theirs = to_dict(sc), to_dict(paper)
    assert len(ours["arms"]) == len(theirs["arms"]) == 2
    for a, b in zip(ours["arms"], theirs["arms"]):
        assert (a["target"]["params"].pop("episodes_per_genome"),
                a["target"]["params"].pop("elitism")) == (25, 10)
        assert (b["target"]["params"].pop("episodes_per_genome"),
                b["target"]["params"].pop("elitism")) == (5, 2)
        assert a["name"] == b["name"] + "_el10_ep25"
        assert {k: v for k, v in a.items() if k != "name"} \
            == {k: v for k, v in b.items() if k != "name"}
    for key in ("trials", "block_hours", "threshold_s", "champion_episodes", "claims"):
        assert ours[key] == theirs[key], key


def test_the_paper_scale_policy_value_scenario_has_a_700_h_neat_source():
    """ort_policy_value with the NEAT source evolved for the paper's 700 h (elitism 10, 25
    episodes per genome, population-parallel); the recording, method, target, baseline and
    claims as ort_policy_value."""
    ours = to_dict(load(str(SCENARIO_DIR / "paper_scale" / "ort_policy_value_paper.yaml")))
    theirs = to_dict(load("ort_policy_value"))
    (a, a_base), (b, b_base) = ours["arms"], theirs["arms"]
    src = a.pop("source")
    assert (src["representation"], src["hours"], src["population_parallel"], src["shared"]) \
        == ("neat", 700.0, True, True)
    assert (src["params"]["episodes_per_genome"], src["params"]["elitism"]) == (25, 10)
    b.pop("source")
    assert {k: v for k, v in a.items() if k != "name"} \
        == {k: v for k, v in b.items() if k != "name"}
    assert a_base == b_base  # the same rbf arm (name and seed): its games are ort_policy_value's
    for key in ("trials", "block_hours", "threshold_s", "claims"):
        assert ours[key] == theirs[key], key


def mutate(path: list, value):
    data = base()
    node = data
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@pytest.mark.parametrize("path, value, match", [
    (["arms", 0, "target", "representation"], "cmacc",
     r"arms\[rbf3v2_to_rbf4v3\]\.target\.representation: unknown representation 'cmacc'; "
     r"valid: \['cmac', 'cmac2d', 'neat', 'nn', 'rbf'\]"),
    (["arms", 0, "source", "representation"], "tiles",
     r"source\.representation: unknown representation 'tiles'.*fixed policies"),
    (["arms", 0, "method"], "ort_magic",
     r"arms\[rbf3v2_to_rbf4v3\]\.method: unknown method 'ort_magic'; valid: \['complexify'"),
    (["arms", 0, "target", "hours"], KeyError, r"arms\[0\]\.target\.hours: missing required"),
    (["arms", 1, "target"], KeyError, r"arms\[1\]\.target: missing required field"),
    (["arms"], KeyError, r"ort_task_transfer\.arms: missing required field"),
    (["trials"], "ten", r"ort_task_transfer\.trials: expected int, got str 'ten'"),
    (["trials"], True, r"trials: expected int, got bool"),
    (["block_hours"], "1h", r"block_hours: expected a number, got str"),
    (["arms", 0, "collect", "tuples"], 2.5, r"collect\.tuples: expected int, got float"),
    (["arms", 0, "target", "params"], {"alpah": 0.1},
     r"target\.params: unknown parameter\(s\) \['alpah'\].*valid: \["),
    (["arms", 0, "method_params"], {"passes": 5, "epochs": 3},
     r"method_params: unknown parameter\(s\) \['epochs'\] for TaskTransferParams; valid: \["),
    (["arms", 0, "targte"], {}, r"arms\[0\]\.targte: unknown field; valid: \["),
    (["arms", 0, "collect"], KeyError, r"\.collect: missing; method task learns from"),
    (["comparisons", 0, "baseline"], "nobody",
     r"comparisons\[0\]\.baseline: unknown arm 'nobody'; valid: \['rbf3v2_to_rbf4v3'"),
    (["claims", 0, "metric"], "vibes", r"claims\[0\]\.metric: unknown metric 'vibes'; valid"),
    (["arms", 0, "target", "task"], "4x3", r"target\.task: task name must look like '3v2'"),
    (["arms", 0, "target", "hours"], 0, r"target\.hours: must be > 0"),
])
def test_bad_fields_are_named(path, value, match):
    with pytest.raises(ValueError, match=match):
        from_dict(mutate(path, value), "ort_task_transfer")


def test_method_and_representation_must_fit():
    data = mutate(["arms", 0, "target", "representation"], "neat")
    with pytest.raises(ValueError, match=r"target\.representation: method task needs a "
                                         r"value target, 'neat' is not"):
        from_dict(data, "x")
    data = base()
    data["arms"][0].update(method="value_to_value", method_params={})
    with pytest.raises(ValueError, match=r"target\.task: method value_to_value needs the "
                                         r"source's task \(3v2\)"):
        from_dict(data, "x")
    data = copy.deepcopy(base())
    data["arms"][1]["source"] = data["arms"][0]["source"]
    with pytest.raises(ValueError, match=r"arms\[rbf4v3\]\.method: missing"):
        from_dict(data, "x")


def test_quick_override_names_unknown_arms():
    data = base()
    data["quick"]["arms"]["ghost"] = {"target": {"hours": 1.0}}
    with pytest.raises(ValueError, match=r"quick\.arms\.ghost: unknown arm"):
        from_dict(data, "ort_task_transfer", quick=True)


def test_user_yaml_file_in_the_same_format(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(base()))
    sc = load(path)
    assert sc.name == "ort_task_transfer" and len(sc.arms) == 2


def test_cli_bad_input_is_one_line_and_nonzero(tmp_path, capsys):
    assert cli.main(["no_such_scenario", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0
    assert err.startswith("experiment: error: unknown scenario 'no_such_scenario'; valid: [")
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(mutate(["arms", 0, "method"], "nope")))
    assert cli.main([str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "method: unknown method 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        cli.main(["complexification", "--quick", "--workers", "0", "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "argument --workers: must be in [1, 4096], got 0" in capsys.readouterr().err


def test_cli_help_works(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--help"])
    assert e.value.code == 0
    assert "--ray" in capsys.readouterr().out
