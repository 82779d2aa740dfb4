"""Every numeric parameter of every registered representation and transfer method, of the task
and of a scenario, tried with NaN, Infinity, a negative number and wrong types (issue 13)."""
import dataclasses
import math
import typing

import pytest

from keeper_agents.representations import REGISTRY, make_representation
from keepaway_sim.typed import resolve_params
from keepaway_sim import TaskConfig
from keepaway_sim.validation import interval
from transfer_tools.experiments import config as scenario_config
from transfer_tools.methods.registry import METHODS

BAD = [math.nan, math.inf, -math.inf, -1, -1e-9, "1", True, None, [1], {"a": 1}]


def numeric_fields(cls):
    """(field name, hint text) of the fields holding numbers (alone or in tuples)."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        text = str(hints[f.name])
        if "int" in text or "float" in text:
            yield f.name, text


PARAM_CLASSES = {f"representation {n}": REGISTRY[n].Params for n in sorted(REGISTRY)}
PARAM_CLASSES.update({f"method {n}": m.params for n, m in sorted(METHODS.items())})
CASES = [(label, cls, name, text) for label, cls in PARAM_CLASSES.items()
         for name, text in numeric_fields(cls)]


def test_every_numeric_parameter_declares_its_range():
    missing = [(label, name) for label, cls, name, _ in CASES
               if name not in getattr(cls, "LIMITS", {})]
    assert not missing, f"numeric parameters without a LIMITS interval: {missing}"
    for _, cls, name, _ in CASES:
        rng = interval(cls.LIMITS[name])
        assert rng.low >= 0, (cls, name, "no parameter here may be negative")


def test_every_default_is_inside_its_range():
    for label, cls in PARAM_CLASSES.items():
        assert resolve_params(cls, {}) == cls(), label
        assert resolve_params(cls, dataclasses.asdict(cls())) == cls(), label


def _bad_for(value, text):
    """`value` as the field's shape: tuples get it as an element."""
    if text.startswith("tuple") and "tuple[tuple" in text:
        return [[value, 0]]
    if "tuple" in text and not isinstance(value, dict) and value is not None:
        return [value]
    return value


@pytest.mark.parametrize("label,cls,name,text", CASES, ids=[f"{c[0]}.{c[2]}" for c in CASES])
def test_bad_numbers_are_rejected_naming_the_field(label, cls, name, text):
    for value in BAD:
        if value is None and "None" in text:
            continue  # None is the documented "default" of optional fields
        bad = _bad_for(value, text)
        with pytest.raises((ValueError, TypeError)) as exc:
            resolve_params(cls, {name: bad})
        assert name in str(exc.value), (value, str(exc.value))


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_representations_reject_nan_through_their_constructor(name, task):
    cls = REGISTRY[name].Params
    for field, text in numeric_fields(cls):
        with pytest.raises(ValueError, match=field):
            make_representation(name, task, {field: _bad_for(math.nan, text)})
    with pytest.raises(ValueError, match="seed"):
        make_representation(name, task, None, seed=-1)


def test_json_nan_and_infinity_reach_the_check():
    import json
    for text in ('{"alpha": NaN}', '{"alpha": Infinity}', '{"alpha": -Infinity}'):
        with pytest.raises(ValueError, match="alpha: must be a finite number"):
            resolve_params(REGISTRY["cmac"].Params, json.loads(text))


@pytest.mark.parametrize("kw", [dict(n_keepers=100), dict(n_keepers=1), dict(n_takers=0),
                                dict(n_keepers=3.5), dict(n_keepers="3"), dict(n_keepers=True),
                                dict(region_size_m=math.nan), dict(region_size_m=math.inf),
                                dict(region_size_m=-20), dict(region_size_m="20"),
                                dict(region_size_m=7.9), dict(region_size_m=1000)])
def test_task_config_rejects_bad_numbers(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        TaskConfig(**kw)


@pytest.mark.parametrize("name", ["100v2", "3v0", "1v1", "3v12", "3v2x", "v2", ""])
def test_task_names_are_validated_in_the_parser(name):
    with pytest.raises(ValueError):
        TaskConfig.from_name(name)


SCENARIO = {"name": "s", "trials": 2, "comparisons": [],
            "arms": [{"name": "a", "target": {"representation": "cmac", "hours": 1.0}}]}


@pytest.mark.parametrize("path,field", [
    (("trials",), "trials"), (("seed",), "seed"), (("block_hours",), "block_hours"),
    (("alpha",), "alpha"), (("threshold_s",), "threshold_s"),
    (("arms", 0, "target", "hours"), "hours"),
    (("arms", 0, "target", "region_size_m"), "region_size_m")])
def test_scenario_numbers_are_checked(path, field):
    import copy
    for value in [math.nan, math.inf, -4, "x", True]:
        data = copy.deepcopy(SCENARIO)
        node = data
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
        with pytest.raises(ValueError, match=field):
            scenario_config.from_dict(data, "s")


@pytest.mark.parametrize("name", ["../../victim", "/tmp/victim", "a/b", "..", ".hidden", ""])
def test_scenario_names_cannot_leave_the_output_folder(name):
    with pytest.raises(ValueError, match="name"):
        scenario_config.from_dict({**SCENARIO, "name": name}, "s")
