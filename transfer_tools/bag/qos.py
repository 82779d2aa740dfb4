"""QoS profiles as rosbag2 (Jazzy, metadata version 9) writes them.

Two spellings of the same list: the MCAP channel metadata `offered_qos_profiles` holds the YAML
text (rosbag2_storage::serialize_rclcpp_qos_vector: yaml-cpp's block style, no final newline);
metadata.yaml holds it as a nested YAML sequence. Enum values are strings (`keep_last`, ...).
"""
from __future__ import annotations

from dataclasses import dataclass

INFINITE = (9223372036, 854775807)  # RMW_DURATION_INFINITE as (sec, nsec)


@dataclass(frozen=True)
class QosProfile:
    """One offered QoS profile; enum values spelled the way Jazzy writes them."""

    history: str = "keep_last"  # keep_last | keep_all | system_default | unknown
    depth: int = 10  # messages kept (keep_last)
    reliability: str = "reliable"  # reliable | best_effort | system_default | best_available
    durability: str = "volatile"  # volatile | transient_local | system_default | best_available
    deadline: tuple[int, int] = INFINITE  # (sec, nsec)
    lifespan: tuple[int, int] = INFINITE
    liveliness: str = "automatic"  # automatic | manual_by_topic | system_default
    liveliness_lease_duration: tuple[int, int] = INFINITE
    avoid_ros_namespace_conventions: bool = False


def qos_lines(profiles: list[QosProfile] | None) -> list[str]:
    """The block-style YAML lines of a profile list (no indentation), rosbag2's key order."""
    lines = []
    for p in profiles if profiles is not None else [QosProfile()]:
        item = [f"history: {p.history}", f"depth: {int(p.depth)}",
                f"reliability: {p.reliability}", f"durability: {p.durability}"]
        for name, value in (("deadline", p.deadline), ("lifespan", p.lifespan)):
            item += [f"{name}:", f"  sec: {int(value[0])}", f"  nsec: {int(value[1])}"]
        item.append(f"liveliness: {p.liveliness}")
        sec, nsec = p.liveliness_lease_duration
        item += ["liveliness_lease_duration:", f"  sec: {int(sec)}", f"  nsec: {int(nsec)}"]
        item.append("avoid_ros_namespace_conventions: "
                    + ("true" if p.avoid_ros_namespace_conventions else "false"))
        lines += ["- " + item[0]] + ["  " + line for line in item[1:]]
    return lines


def qos_yaml(profiles: list[QosProfile] | None = None) -> str:
    """The channel metadata text of `offered_qos_profiles` (default: one default profile)."""
    lines = qos_lines(profiles)
    return "\n".join(lines) if lines else "[]"


def parse_qos(text: str) -> list[QosProfile]:
    """Channel metadata text (either rosbag2 spelling: strings or Humble's integers) -> profiles.

    Unreadable text gives []: the QoS is advisory, a bag is still readable without it.
    """
    import yaml
    try:
        items = yaml.safe_load(text or "[]") or []
    except yaml.YAMLError:
        return []
    if not isinstance(items, list):
        return []
    names = {
        "history": {1: "keep_last", 2: "keep_all", 0: "system_default"},
        "reliability": {1: "reliable", 2: "best_effort", 0: "system_default"},
        "durability": {1: "transient_local", 2: "volatile", 0: "system_default"},
        "liveliness": {1: "automatic", 3: "manual_by_topic", 0: "system_default"},
    }
    out = []
    for item in items:
        if not isinstance(item, dict):
            continue
        try:
            enums = {k: (names[k].get(item.get(k), "unknown") if isinstance(item.get(k), int)
                         else str(item.get(k, getattr(QosProfile, k)))) for k in names}
            times = {k: (int(item[k]["sec"]), int(item[k]["nsec"])) if k in item else INFINITE
                     for k in ("deadline", "lifespan", "liveliness_lease_duration")}
            out.append(QosProfile(depth=int(item.get("depth", 0)), **enums, **times,
                                  avoid_ros_namespace_conventions=bool(
                                      item.get("avoid_ros_namespace_conventions", False))))
        except (TypeError, ValueError, KeyError):
            continue
    return out
