"""QoS profiles as rosbag2 (Jazzy) writes them into the channel metadata `offered_qos_profiles`."""
from __future__ import annotations

from dataclasses import dataclass

_INFINITE = {"sec": 9223372036, "nsec": 854775807}  # rmw's "infinite" duration


@dataclass(frozen=True)
class QosProfile:
    """One offered QoS profile; enum values spelled the way Jazzy writes them."""

    history: str = "keep_last"  # keep_last | keep_all
    depth: int = 10  # messages kept (keep_last)
    reliability: str = "reliable"  # reliable | best_effort
    durability: str = "volatile"  # volatile | transient_local
    liveliness: str = "automatic"  # automatic | manual_by_topic


def _duration(name: str) -> str:
    return f"  {name}:\n    sec: {_INFINITE['sec']}\n    nsec: {_INFINITE['nsec']}\n"


def qos_yaml(profiles: list[QosProfile] | None = None) -> str:
    """The YAML list of QoS settings for `offered_qos_profiles` (default: one default profile)."""
    text = ""
    for p in profiles if profiles is not None else [QosProfile()]:
        text += (
            f"- history: {p.history}\n  depth: {p.depth}\n  reliability: {p.reliability}\n"
            f"  durability: {p.durability}\n" + _duration("deadline") + _duration("lifespan")
            + f"  liveliness: {p.liveliness}\n" + _duration("liveliness_lease_duration")
            + "  avoid_ros_namespace_conventions: false\n"
        )
    return text
