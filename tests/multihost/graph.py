"""One Keepaway graph spread over hosts: simulator, three keepers, optional recorder."""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

from hosts import KEEPER, RECORDER, SIM, HostProcesses
from netns import Host
from node_procs import Sim


@dataclass(frozen=True)
class Placement:
    """Which host runs what."""

    sim: Host
    keepers: tuple[Host, Host, Host]
    recorder: Host | None = None


def run_graph(procs: HostProcesses, where: Placement, sim_args: list[str],
              keeper_args: list[str], bag: Path | None = None, timeout_s: float = 600) -> dict:
    """Start the keepers (and recorder), run the simulator to its end; its JSON summary."""
    record = bag is not None
    readers = "2" if record else "1"
    if record:
        # closing SIGINTs every node at once: the recorder records while the keepers flush,
        # bounded well inside close()'s 20 s (a cut link may hide a keeper's leaving)
        recorder = procs.node(where.recorder, "recorder", RECORDER, "--output", str(bag),
                              "--task", "3v2", "--drain-timeout", "5")
    for k, host in enumerate(where.keepers):
        procs.node(host, f"keeper_{k}", KEEPER, "--agent", f"keeper_{k}", "--min-subscribers",
                   readers, "--no-save-on-exit", *keeper_args)
    # keepers on other hosts start in their own time: wait for them (an event, not a delay)
    sim = Sim(procs.node(where.sim, "simulator", SIM, "--json", "--min-subscribers", readers,
                         "--wait-keepers", "600", *sim_args, pipe=True))
    try:
        end = sim.result(timeout_s)
    except AssertionError as exc:
        raise AssertionError(f"{exc}\n{procs.log(sim.proc)[-3000:]}") from None
    if record:
        procs.close()  # SIGINT: the recorder closes the bag
        assert recorder.returncode == 0, procs.log(recorder)[-3000:]
    return end


def bag_messages(bag: Path) -> dict[str, list[str]]:
    """Each topic's messages, deserialized, as exact reprs (NaN equals NaN) in recorded order
    (a bag file or bag directory).

    Compared decoded, not as bytes: CDR alignment padding is not zeroed by the serializer, so
    two runs that send equal messages may record different padding bytes."""
    import importlib

    from mcap.reader import make_reader
    from rclpy.serialization import deserialize_message
    files = [bag] if bag.is_file() else sorted(bag.glob("*.mcap"))
    assert files, f"no MCAP file at {bag}"
    out: dict[str, list[str]] = defaultdict(list)
    for path in files:
        with path.open("rb") as f:
            for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
                pkg, kind, name = schema.name.split("/")
                cls = getattr(importlib.import_module(f"{pkg}.{kind}"), name)
                out[channel.topic].append(repr(deserialize_message(message.data, cls)))
    return dict(out)
