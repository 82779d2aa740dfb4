"""Every keepaway_msgs type constructs, serializes and deserializes with its values intact."""
import importlib
import math
import pathlib

import pytest
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message

MSG_DEFS = pathlib.Path(__file__).resolve().parents[2] / "msg_defs"
MESSAGES = sorted(p.stem for p in (MSG_DEFS / "msg").glob("*.msg"))
SERVICES = sorted(p.stem for p in (MSG_DEFS / "srv").glob("*.srv"))

# A non-default value for each field type used by the package.
SAMPLES = {
    "boolean": True,
    "uint8": 2,
    "int16": -1,
    "uint32": 4_000_000_000,
    "uint64": 2**40 + 3,
    "float": 1.5,
    "double": -2.25,
    "string": "keeper_1",
    "sequence<double>": [0.5, -1.25, 180.0],
    "builtin_interfaces/Time": Time(sec=12, nanosec=300_000_000),
}


def get_interface(name):
    """keepaway_msgs/msg/X -> the generated class (rosidl_runtime_py is not on PyPI)."""
    package, kind, type_name = name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), type_name)


def filled(cls):
    """An instance of cls with every field set to a non-default sample value."""
    msg = cls()
    for field, kind in msg.get_fields_and_field_types().items():
        assert kind in SAMPLES, f"{cls.__name__}.{field}: no sample for type {kind}"
        setattr(msg, field, SAMPLES[kind])
    return msg


def assert_same_values(msg, back):
    """Field by field against the samples (float32 fields compared to float32 precision)."""
    for field, kind in msg.get_fields_and_field_types().items():
        value, sample = getattr(back, field), SAMPLES[kind]
        if isinstance(sample, float):
            assert math.isclose(value, sample, rel_tol=1e-6), field
        elif isinstance(sample, list):
            assert list(value) == sample, field
        else:
            assert value == sample, field


def test_interface_files_found():
    assert {"AgentState", "Decision", "Experience", "EpisodeSummary"} <= set(MESSAGES)
    assert {"SwapRepresentation", "SaveCheckpoint"} <= set(SERVICES)


@pytest.mark.parametrize("name", MESSAGES)
def test_message_round_trip(name):
    cls = get_interface(f"keepaway_msgs/msg/{name}")
    msg = filled(cls)
    back = deserialize_message(serialize_message(msg), cls)
    assert back == msg
    assert_same_values(msg, back)
    assert back != cls(), "sample values must differ from the defaults"


@pytest.mark.parametrize("name", SERVICES)
def test_service_round_trip(name):
    srv = get_interface(f"keepaway_msgs/srv/{name}")
    for cls in (srv.Request, srv.Response):
        msg = filled(cls)
        back = deserialize_message(serialize_message(msg), cls)
        assert back == msg
        assert back != cls()


def test_constants_documented_in_agent_state():
    from keepaway_msgs.msg import AgentState, EpisodeSummary
    assert (AgentState.END_NONE, AgentState.END_BALL_OUT, AgentState.END_TAKEN) == (0, 1, 2)
    assert (EpisodeSummary.END_BALL_OUT, EpisodeSummary.END_TAKEN) == (1, 2)
