"""`ros2 param list/describe/get/set/dump` on every keepaway node, with the real ros2cli.

Each node starts once for the module (`nodes`): the simulator (realtime, frozen at one cycle a
minute by a --params-file), three keepers (keeper_0 learning with the shipped keeper.yaml and
-p representation:=rbf), the recorder, a replay of a small bag and an offline keeper. The checks:
every setting is listed and described (type, description, read_only); get says the value in use
(flag over -p over file); a read-only parameter is rejected with a reason; a changeable one
changes what the node does; and `ros2 param dump` loads back with --params-file into a new node
(started in a domain of its own, so the module's nodes keep running) that reports the same values.
"""
from __future__ import annotations

import time

import pytest
import yaml

import ros2_tools
import ros_domain
from keepaway_sim.ros.node_params import fields_of

pytestmark = [pytest.mark.ros, pytest.mark.slow]

REPLAY_END = "/keepaway_replay/end"
PROBE_TOPIC = "/params_probe/clock"  # what the replayed bag holds (no keepaway topic)


def specs():
    """node name -> (config class, rules, kinds) of every node of the module."""
    from keeper_agents.ros import keeper_node as K
    from keeper_agents.ros import offline_keeper as O
    from keepaway_sim.ros import simulator_node as S
    from transfer_tools.ros import recorder_node as R
    from transfer_tools.ros import replay_node as P
    keeper = (K.KeeperConfig, K.RULES, None)
    return {"/keepaway_simulator": (S.SimConfig, S.RULES, None), "/keeper_0": keeper,
            "/keeper_1": keeper, "/keeper_2": keeper,
            "/keepaway_recorder": (R.RecorderConfig, R.RULES, None),
            "/keepaway_replay": (P.ReplayConfig, P.RULES, None),
            "/offline_keeper_0": (O.OfflineConfig, O.RULES, O.KINDS)}


SPECS = specs()
TYPE_NAMES = {"bool": "boolean", "int": "integer", "float": "double", "strs": "string array"}


def write_probe_bag(path, n: int = 30) -> None:
    from transfer_tools.bag import BagWriter
    with BagWriter(path) as w:
        for i in range(n):
            t = i * 100_000_000
            w.write(PROBE_TOPIC, {"clock": {"sec": t // 10**9, "nanosec": t % 10**9}}, t,
                    type_name="rosgraph_msgs/msg/Clock")


class Nodes:
    """The module's running nodes (ros2 run), their files and logs."""

    def __init__(self, ros2, procs, tools_venv):
        self.ros2, self.procs, tmp = ros2, procs, procs.tmp
        self.tmp = tmp
        sim_file = tmp / "sim.yaml"
        sim_file.write_text("/keepaway_simulator:\n  ros__parameters:\n    cycle_ms: 60000.0\n"
                            "    seed: 9\n    field_every: 3\n")
        shipped = tools_venv / "share" / "keepaway" / "config" / "keeper.yaml"
        self.bag = tmp / "probe_bag"
        write_probe_bag(self.bag)
        run = procs.run
        run("keeper_0", "keeper", "--checkpoint-out", str(tmp / "keeper_0.npz"),
            "--ros-args", "--params-file", str(shipped), "-p", "representation:=rbf")
        for k in (1, 2):
            run(f"keeper_{k}", "keeper", "--agent", f"keeper_{k}", "--policy", "hand_coded",
                "--checkpoint-out", str(tmp / f"keeper_{k}.npz"))
        run("recorder", "recorder", "-o", str(tmp / "run_bag"), "--ros-args",
            "-p", "discover_every_s:=3600.0", "-p", "compression:=none")
        run("simulator", "simulator", "--mode", "realtime", "--hours", "1000", "--seed", "5",
            "--ros-args", "--params-file", str(sim_file), "-p", "field_every:=0")
        run("replay", "replay", "--ros-args", "-p", f"bag:={self.bag}", "-p", "rate:=0.000001",
            "-p", "progress_every_s:=0.0")
        run("offline", "offline_keeper", "--out", str(tmp / "offline.npz"), "--ros-args",
            "-p", "target:=rbf", "-p", "last:=40",  # the replay's end marker is not its end:
            "-r", f"{REPLAY_END}:=/params_probe/no_end")

    def wait_listed(self, timeout_s: float = 360):
        """Every node answers `ros2 param list` with all its settings."""
        return self.ros2.until(["param", "list", "--param-type"],
                               lambda r: all(set(fields(n)) <= set(param_types(r.stdout, n))
                                             for n in SPECS), timeout_s)

    def running(self, name: str) -> None:
        proc = self.procs.procs[name]
        assert proc.poll() is None, f"{name} ended ({proc.returncode})\n{self.procs.log(name)}"


@pytest.fixture(scope="module")
def nodes(ros2, ros2_tools_venv, tmp_path_factory):
    procs = ros2_tools.Processes(ros2, tmp_path_factory.mktemp("params"))
    try:
        graph = Nodes(ros2, procs, ros2_tools_venv)
        graph.wait_listed()
    except BaseException:
        print(procs.logs())
        procs.close()
        raise
    yield graph
    procs.close()


@pytest.fixture(scope="module")
def other_domain(ros2_tools_venv):
    """A Ros2 runner in a ROS domain of its own (nodes loaded from dumps run there)."""
    domain, lock = ros_domain.claim_domain()
    runner = ros2_tools.Ros2(ros2_tools_venv)
    runner.env["ROS_DOMAIN_ID"] = str(domain)
    yield runner
    runner.daemon_stop()
    lock.close()


def fields(node: str):
    cls, rules, kinds = SPECS[node]
    return {f.name: f for f in fields_of(cls, rules, kinds)}


def param_types(listing: str, node: str) -> dict[str, str]:
    """`ros2 param list --param-type` (every node): name -> type of one node's parameters."""
    out, current = {}, None
    for line in listing.splitlines():
        if not line.startswith(" ") and line.endswith(":"):
            current = line[:-1]
        elif current == node and "(type: " in line:
            name, kind = line.strip().split(" (type: ")
            out[name] = kind.rstrip(")")
    return out


def dump(ros2, node: str) -> dict:
    """`ros2 param dump NODE`, parsed; retried until the node's parameters come back."""
    def ok(r):
        try:
            return r.returncode == 0 and yaml.safe_load(r.stdout)[node]["ros__parameters"]
        except (yaml.YAMLError, TypeError, KeyError):
            return False
    result = ros2.until(["param", "dump", node, "--timeout", "10"], ok, 240)
    return result.stdout


def get(ros2, node: str, name: str) -> str:
    """The value `ros2 param get` prints (type label stripped)."""
    result = ros2("param", "get", node, name, "--timeout", "10", "--hide-type")
    assert result.returncode == 0, result.stderr
    return result.stdout.strip()


def set_param(ros2, node: str, name: str, value: str):
    """`ros2 param set`: (successful, the line it printed)."""
    result = ros2("param", "set", node, name, value, "--timeout", "10")
    assert result.returncode == 0, result.stderr
    if result.stdout.startswith("Set parameter successful"):
        return True, result.stdout.strip()
    assert result.stderr.startswith("Setting parameter failed"), result.stdout + result.stderr
    return False, result.stderr.strip()


# ---- list and describe -------------------------------------------------------------------------
def test_list_shows_every_setting_of_every_node_with_its_type(nodes):
    listing = nodes.wait_listed().stdout
    for node in SPECS:
        types = param_types(listing, node)
        for name, f in fields(node).items():
            assert types[name] == TYPE_NAMES.get(f.kind, "string"), (node, name)
        assert "use_sim_time" in types, node


@pytest.mark.parametrize("node", ["/keepaway_simulator", "/keeper_0", "/keepaway_recorder",
                                  "/keepaway_replay", "/offline_keeper_0"])
def test_describe_gives_description_range_and_read_only(nodes, ros2, node):
    want = fields(node)
    result = ros2("param", "describe", node, *want, "--timeout", "10")
    assert result.returncode == 0, result.stderr
    blocks = {b.splitlines()[0].strip(): b for b in result.stdout.split("Parameter name: ")[1:]}
    assert set(blocks) == set(want), result.stdout
    for name, f in want.items():
        block = blocks[name]
        assert f"  Description: {f.description}\n" in block, (name, block)
        assert ("Read only: true" in block) == (not f.rule.changeable), (name, block)
        if f.kind in ("int", "float") and f.rule.lo is not None:
            assert "Min value: " in block, (name, block)


# ---- get: the value in use ---------------------------------------------------------------------
@pytest.mark.parametrize("node, name, value", [
    ("/keepaway_simulator", "seed", "5"),          # the flag wins over the file's 9
    ("/keepaway_simulator", "field_every", "0"),   # -p wins over the file's 3
    ("/keeper_0", "region_size_m", "20.0"),        # from the shipped keeper.yaml
    ("/keepaway_recorder", "compression", "none"),
    ("/keepaway_replay", "rate", "1e-06"),
    ("/offline_keeper_0", "target", "rbf"),
])
def test_get_says_the_value_in_use(nodes, ros2, node, name, value):
    assert get(ros2, node, name) == value


# ---- set: read-only rejected with a reason -----------------------------------------------------
@pytest.mark.parametrize("node, name, value, before", [
    ("/keepaway_simulator", "task", "4v3", "3v2"),
    ("/keeper_0", "agent", "keeper_1", "keeper_0"),
    ("/keepaway_recorder", "compression", "zstd", "none"),
    ("/keepaway_replay", "bag", "x.mcap", None),
    ("/offline_keeper_0", "method", "task", "value_to_value"),
])
def test_set_of_a_read_only_parameter_is_rejected_with_a_reason(nodes, ros2, node, name, value,
                                                                 before):
    ok, line = set_param(ros2, node, name, value)
    assert not ok and "read-only" in line, line
    assert get(ros2, node, name) == (before if before is not None else str(nodes.bag))


@pytest.mark.parametrize("node, name, value, words, before", [
    ("/keepaway_simulator", "cycle_ms", "0.0", "cycle_ms", "60000.0"),  # out of range
    ("/keepaway_simulator", "cycle_ms", "50", "type", "60000.0"),       # an integer for a double
    ("/keeper_1", "representation", "rbf", "policy", "cmac"),          # a policy keeper: no swap
])
def test_a_bad_value_is_rejected_with_a_reason_and_the_node_runs_on(nodes, ros2, node, name,
                                                                    value, words, before):
    ok, line = set_param(ros2, node, name, value)
    assert not ok and words in line, line
    assert get(ros2, node, name) == before


# ---- set: a changeable parameter changes what the node does ------------------------------------
def test_set_cycle_ms_changes_the_simulators_pace(nodes, ros2):
    """At one cycle a minute no episode ends within the wait; at 20 ms episodes end."""
    try:
        assert set_param(ros2, "/keepaway_simulator", "cycle_ms", "20.0")[0]
        assert get(ros2, "/keepaway_simulator", "cycle_ms") == "20.0"
        ros2.until(["topic", "echo", "--once", "/keepaway/episodes"],
                   lambda r: r.returncode == 0 and "duration_cycles" in r.stdout, 300)
    finally:  # frozen again: the rest of the module costs no CPU
        set_param(ros2, "/keepaway_simulator", "cycle_ms", "60000.0")
    nodes.running("simulator")


def test_set_representation_and_checkpoint_out_change_the_keeper(nodes, ros2):
    """keeper_0 acts with rbf (-p); after `param set` a save without a path writes the new
    checkpoint_out, holding the swapped-in representation."""
    from keeper_agents.checkpoint import read_checkpoint
    target = nodes.tmp / "keeper_0_swapped.npz"
    was = get(ros2, "/keeper_0", "representation")
    new = "cmac" if was == "rbf" else "rbf"
    assert set_param(ros2, "/keeper_0", "checkpoint_out", str(target))[0]
    assert set_param(ros2, "/keeper_0", "representation", new)[0]

    def saved_new(r):
        if r.returncode != 0 or "success=True" not in r.stdout or not target.is_file():
            return False
        return read_checkpoint(target)[0].get("name") == new
    ros2.until(["service", "call", "/keepaway/keeper_0/save_checkpoint",
                "keepaway_msgs/srv/SaveCheckpoint", "{path: ''}"], saved_new, 240)
    assert get(ros2, "/keeper_0", "representation") == new
    nodes.running("keeper_0")


def test_set_discover_every_s_makes_the_recorder_find_a_new_topic(nodes, ros2, ros2_procs):
    """Started looking once an hour, the recorder subscribes to a new topic within the wait
    only after discover_every_s is set short."""
    topic = "/keepaway/params_probe"
    ros2_procs.start("pub", "topic", "pub", "-r", "2", topic, "std_msgs/msg/String",
                     "{data: probe}")
    try:
        assert set_param(ros2, "/keepaway_recorder", "discover_every_s", "0.05")[0]
        ros2.until(["topic", "info", topic],
                   lambda r: "Subscription count: 1" in r.stdout, 240)
    finally:
        set_param(ros2, "/keepaway_recorder", "discover_every_s", "3600.0")
    nodes.running("recorder")


def test_set_fast_makes_the_stalled_replay_reach_its_end(nodes, ros2):
    """At 1e-6 times the recorded pace the bag takes days; set fast (and loop, so the node
    stays for the other tests) it reaches its end and says so on its end topic."""
    try:
        assert set_param(ros2, "/keepaway_replay", "loop", "true")[0]
        assert set_param(ros2, "/keepaway_replay", "fast", "true")[0]
        ros2.until(["topic", "echo", "--once", REPLAY_END, "std_msgs/msg/String",
                    "--qos-durability", "transient_local", "--qos-reliability", "reliable"],
                   lambda r: r.returncode == 0 and "data:" in r.stdout, 240)
    finally:
        set_param(ros2, "/keepaway_replay", "fast", "false")
    nodes.running("replay")


# ---- dump -> --params-file -> a new node with the same values ----------------------------------
# (node, executable, arguments for the new node: outputs that must not clash, the
# parameters these override)
RELOADS = [
    ("/keepaway_simulator", "simulator", (), ()),
    ("/keeper_1", "keeper", ("--checkpoint-out", "{tmp}/keeper_1.reloaded.npz"),
     ("checkpoint_out",)),  # no --agent: the dump's own values name the node
    ("/keepaway_recorder", "recorder", ("-o", "{tmp}/reloaded_bag"), ("output",)),
    ("/keepaway_replay", "replay", (), ()),
    ("/offline_keeper_0", "offline_keeper", (), ()),
]


@pytest.fixture(scope="module")
def reloaded(nodes, ros2, other_domain):
    """Every node's dump, and a new node started from it (`--ros-args --params-file DUMP`) in
    another domain: node -> (dumped parameters, the new node's dumped parameters)."""
    tmp = nodes.tmp / "reloaded"
    tmp.mkdir()
    procs = ros2_tools.Processes(other_domain, tmp)
    dumps = {}
    try:
        for node, exe, extra, _ in RELOADS:
            text = dump(ros2, node)
            path = tmp / f"{node.strip('/')}.yaml"
            path.write_text(text)
            dumps[node] = yaml.safe_load(text)[node]["ros__parameters"]
            procs.run(node.strip("/"), exe, *[a.format(tmp=tmp) for a in extra],
                      "--ros-args", "--params-file", str(path), cwd=tmp)
        again = {node: yaml.safe_load(dump(other_domain, node))[node]["ros__parameters"]
                 for node, *_ in RELOADS}
    except BaseException:
        print(procs.logs())
        procs.close()
        raise
    yield {n: (dumps[n], again[n]) for n in dumps}, procs
    procs.close()


@pytest.mark.parametrize("node, skip", [(r[0], r[3]) for r in RELOADS])
def test_dump_loads_back_into_a_new_node(reloaded, node, skip):
    values, _ = reloaded
    dumped, again = values[node]
    assert set(fields(node)) <= set(dumped)
    assert {k: v for k, v in again.items() if k not in skip} == \
        {k: v for k, v in dumped.items() if k not in skip}


def test_set_idle_timeout_makes_the_reloaded_offline_keeper_give_up(reloaded, other_domain):
    """idle_timeout_s 0 waits forever; set to 1 s with no experience coming, the (reloaded,
    disposable) offline keeper gives up and ends."""
    _, procs = reloaded
    proc = procs.procs["offline_keeper_0"]
    assert proc.poll() is None, procs.log("offline_keeper_0")
    assert set_param(other_domain, "/offline_keeper_0", "idle_timeout_s", "1.0")[0]
    deadline = time.monotonic() + 240
    while proc.poll() is None:
        assert time.monotonic() < deadline, procs.log("offline_keeper_0")
        time.sleep(0.5)
    log = procs.log("offline_keeper_0")
    assert proc.returncode == 1 and "no experience tuple in 1 s" in log, log
