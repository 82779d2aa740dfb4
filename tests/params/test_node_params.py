"""The shared parameter helper in one process: descriptors from the config dataclass, -p and
--params-file, flag precedence, read-only and bad values rejected with a reason, changes applied."""
from __future__ import annotations

import math
from dataclasses import dataclass

import pytest
from rcl_interfaces.msg import ParameterType

from keepaway_sim.ros.node_params import ConfigError, NodeParams, Rule, declare_config
from keepaway_sim.ros.simulator_node import RULES, SimConfig


@pytest.fixture
def make_node():
    """make_node(*ros_args) -> an rclpy Node in its own context with those --ros-args."""
    import rclpy
    from rclpy.node import Node
    made = []

    def make(*ros_args, name="keepaway_simulator"):
        context = rclpy.Context()
        rclpy.init(context=context, args=["test", "--ros-args", *ros_args] if ros_args else None)
        node = Node(name, context=context)
        made.append((node, context))
        return node
    yield make
    for node, context in made:
        node.destroy_node()
        context.try_shutdown()


def sim_params(node, explicit=None, check=None):
    return NodeParams(node, SimConfig, RULES, explicit or {}, check)


def test_every_field_is_declared_with_its_descriptor(make_node):
    node = make_node()
    sim_params(node)
    for name in SimConfig.__dataclass_fields__:
        d = node.describe_parameter(name)
        assert d.description and d.description != name, name
        assert d.read_only == (not RULES.get(name, Rule()).changeable), name
    assert node.describe_parameter("cycle_ms").type == ParameterType.PARAMETER_DOUBLE
    assert node.describe_parameter("episodes").type == ParameterType.PARAMETER_INTEGER
    assert node.describe_parameter("noise").type == ParameterType.PARAMETER_BOOL
    assert node.describe_parameter("task").type == ParameterType.PARAMETER_STRING
    r = node.describe_parameter("cycle_ms").floating_point_range[0]
    assert (r.from_value, r.to_value) == (1.0, 60_000.0)
    assert node.describe_parameter("episodes").integer_range[0].from_value == 0
    assert "lockstep" in node.describe_parameter("mode").additional_constraints
    assert node.get_parameter("cycle_ms").value == SimConfig().cycle_ms


def test_ros_args_and_params_file_set_the_config(make_node, tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("/keepaway_simulator:\n  ros__parameters:\n    task: 4v3\n    seed: 7\n"
                 "    cycle_ms: 20.0\n")
    node = make_node("--params-file", str(f), "-p", "seed:=9", "-p", "mode:=realtime")
    cfg = sim_params(node).config
    assert (cfg.task, cfg.seed, cfg.cycle_ms, cfg.mode) == ("4v3", 9, 20.0, "realtime")
    assert node.get_parameter("seed").value == 9


def test_an_explicit_flag_wins_and_the_parameter_says_so(make_node):
    node = make_node("-p", "seed:=9", "-p", "task:=4v3")
    cfg = sim_params(node, {"seed": 3}).config
    assert (cfg.seed, cfg.task) == (3, "4v3")
    assert node.get_parameter("seed").value == 3


@pytest.mark.parametrize("arg, words", [
    ("cycle_ms:=0.0", "out of range"), ("cycle_ms:=.nan", "cycle_ms"),
    ("mode:=fast", "must be one of lockstep, realtime"), ("cycle_ms:=50", "type"),
    ("episodes:=-1", "out of range"),
])
def test_bad_start_values_are_one_line_errors(make_node, arg, words):
    node = make_node("-p", arg)
    with pytest.raises(ConfigError) as e:
        sim_params(node)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_the_nodes_check_rejects_a_bad_combination(make_node):
    from keepaway_sim.ros.simulator_node import check_config
    node = make_node("-p", "task:=1v1")
    with pytest.raises(ConfigError, match="task"):
        sim_params(node, check=check_config)


def test_read_only_rejected_changeable_applied_bad_values_kept_out(make_node):
    from rclpy.parameter import Parameter
    node = make_node("-p", "mode:=realtime")
    params = sim_params(node)
    seen = []
    params.handle("cycle_ms", seen.append)
    r = node.set_parameters([Parameter("task", value="4v3")])[0]
    assert not r.successful and "read-only" in r.reason
    assert params.config.task == "3v2" and node.get_parameter("task").value == "3v2"
    for bad in (math.nan, math.inf, -5.0, 0.0):
        r = node.set_parameters([Parameter("cycle_ms", value=bad)])[0]
        assert not r.successful and r.reason, bad
    assert seen == [] and params.config.cycle_ms == 100.0
    r = node.set_parameters([Parameter("cycle_ms", value=25.0)])[0]
    assert r.successful
    assert [c.cycle_ms for c in seen] == [25.0] and params.config.cycle_ms == 25.0
    assert node.get_parameter("cycle_ms").value == 25.0


def test_a_validator_rejects_with_its_reason(make_node):
    from rclpy.parameter import Parameter
    node = make_node()
    params = sim_params(node)

    def only_realtime(cfg):
        raise ValueError("cycle_ms paces realtime mode only")
    params.handle("cycle_ms", lambda cfg: None, only_realtime)
    r = node.set_parameters([Parameter("cycle_ms", value=50.0)])[0]
    assert not r.successful and r.reason == "cycle_ms paces realtime mode only"
    assert node.get_parameter("cycle_ms").value == 100.0


@dataclass(frozen=True)
class Odd:
    """Optional and tuple fields, as replay and the offline keeper have."""

    topics: tuple[str, ...] = ()
    """topics"""
    episodes: tuple[int, int] | None = None
    """episodes"""
    end_s: float | None = None
    """end"""
    extra: dict | None = None
    """json"""


def test_optional_and_tuple_fields_round_trip(make_node):
    node = make_node("-p", "topics:=/a /b", "-p", "episodes:=2:5", "-p", "end_s:=3.5",
                     "-p", """extra:='{"k": 1}'""", name="odd")
    cfg = NodeParams(node, Odd, {"end_s": Rule(lo=0.0, none=0.0)}, {}).config
    assert cfg == Odd(("/a", "/b"), (2, 5), 3.5, {"k": 1})
    cfg = NodeParams(make_node(name="odd2"), Odd, {"end_s": Rule(lo=0.0, none=0.0)}, {}).config
    assert cfg == Odd((), None, None, None)
    with pytest.raises(ConfigError, match="FIRST:LAST"):
        NodeParams(make_node("-p", "episodes:=5:2", name="odd3"), Odd, {}, {})


def test_a_node_named_by_a_parameter_is_made_under_that_name(make_node):
    from keeper_agents.ros.keeper_node import RULES as K, KeeperConfig
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context, args=["test", "--ros-args", "-p", "agent:=keeper_2"])
    from rclpy.node import Node
    made = []

    def node_named(name):
        made.append(name)
        return Node(name, context=context)
    try:
        node, params = declare_config(node_named, lambda c: c.agent, KeeperConfig, K, {})
        assert node.get_name() == "keeper_2" and params.config.agent == "keeper_2"
        assert made == ["keeper_0", "keeper_2"]
        node.destroy_node()
    finally:
        context.try_shutdown()


def test_the_physics_preset_is_a_read_only_choice(make_node):
    from rclpy.parameter import Parameter

    from keepaway_sim import TaskConfig
    from keepaway_sim.params import physics_preset
    from keepaway_sim.ros.simulator_node import check_config
    node = make_node("-p", "physics:=server19")
    cfg = sim_params(node, check=check_config).config
    assert cfg.physics == "server19"
    task = TaskConfig.from_name(cfg.task, cfg.region_size_m, cfg.physics)
    assert physics_preset(task.physics) == physics_preset("server19") != physics_preset("v9")
    assert node.describe_parameter("physics").read_only
    r = node.set_parameters([Parameter("physics", value="v9")])[0]
    assert not r.successful and "read-only" in r.reason
    with pytest.raises(ConfigError, match="must be one of server19, v9"):
        sim_params(make_node("-p", "physics:=v12"))


def test_a_dump_names_the_node_it_was_taken_from(tmp_path):
    """`ros2 param dump /keeper_1` loads into a keeper started without --agent: the file's one
    section whose own values name the node gives the name; several such sections, none."""
    from keeper_agents.ros.keeper_node import RULES as K, KeeperConfig
    import rclpy
    from rclpy.node import Node
    dump = tmp_path / "keeper_1.yaml"
    dump.write_text("/keeper_1:\n  ros__parameters:\n    agent: keeper_1\n    seed: 4\n"
                    "/keeper_2:\n  ros__parameters:\n    agent: keeper_9\n"
                    "/**:\n  ros__parameters:\n    learn: false\n")
    both = tmp_path / "both.yaml"
    both.write_text("/keeper_1:\n  ros__parameters:\n    agent: keeper_1\n"
                    "/keeper_2:\n  ros__parameters:\n    agent: keeper_2\n")
    for path, name, seed, learn in ((dump, "keeper_1", 4, False), (both, "keeper_0", 0, True)):
        argv = ["keeper", "--ros-args", "--params-file", str(path)]
        context = rclpy.Context()
        rclpy.init(context=context, args=argv)
        try:
            node, params = declare_config(lambda n: Node(n, context=context), lambda c: c.agent,
                                          KeeperConfig, K, {}, argv=argv)
            assert node.get_name() == name and params.config.agent == name
            assert (params.config.seed, params.config.learn) == (seed, learn)
            node.destroy_node()
        finally:
            context.try_shutdown()
