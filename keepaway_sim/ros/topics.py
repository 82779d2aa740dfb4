"""Topic names and QoS profiles shared by every keepaway node (docs/architecture.md, Messages)."""

from rclpy.duration import Duration
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)

from keepaway_sim.clock import CYCLE_S  # noqa: F401 (the nodes read T.CYCLE_S)

EPISODES = "/keepaway/episodes"
FIELD = "/keepaway/field"
CLOCK = "/clock"
# latched std_msgs/String from the recorder once it matched every topic it was asked to record
RECORDER_READY = "/keepaway_recorder/ready"

# Reliable with a deep history: a reader that lags (recorder, busy keeper) loses nothing unless it
# falls more than DEPTH messages behind; keep_last never blocks the simulator.
DEPTH = 1000
STREAM_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=DEPTH,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
# A keeper's decisions: also asserts the writer's liveliness (done by DDS's own threads, so a
# keeper starved of CPU stays alive; a killed one is not alive after the lease). In lockstep
# the simulator waits for a live keeper and defaults only a dead or silent one.
LIVELINESS_LEASE_S = 5.0
DECISION_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=DEPTH,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE,
                          liveliness=LivelinessPolicy.AUTOMATIC,
                          liveliness_lease_duration=Duration(seconds=LIVELINESS_LEASE_S))
# Readers keep all: a burst a reader is slow to take waits in its history, nothing is replaced.
READER_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=DEPTH,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)


def agent_name(keeper: int) -> str:
    """Agent id of keeper k: "keeper_k"."""
    return f"keeper_{keeper}"


def keeper_index(agent: str) -> int:
    """Inverse of agent_name; ValueError for anything else."""
    prefix, _, index = agent.partition("_")
    if prefix != "keeper" or not index.isdigit():
        raise ValueError(f"agent id must look like 'keeper_0', got {agent!r}")
    return int(index)


def state_topic(agent: str) -> str:
    return f"/keepaway/{agent}/state"


def decision_topic(agent: str) -> str:
    return f"/keepaway/{agent}/decision"


def experience_topic(agent: str) -> str:
    return f"/keepaway/{agent}/experience"


def stamp_from_cycles(stamp, total_cycles: int) -> None:
    """Set a builtin_interfaces/Time in place to total_cycles x 100 ms."""
    stamp.sec, rem = divmod(int(total_cycles), 10)
    stamp.nanosec = rem * 100_000_000


def use_fast_dds_profile() -> None:
    """Point Fast DDS at keepaway's XML defaults (fast repair of lost samples) unless the user
    chose a profile file; call before rclpy.init."""
    import os
    path = os.path.join(os.path.dirname(__file__), "fastdds_profile.xml")
    if not os.path.isfile(path):  # an install without the package data: Fast DDS defaults
        return
    os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", path)
    os.environ.setdefault("FASTDDS_DEFAULT_PROFILES_FILE", path)
