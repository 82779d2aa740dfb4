"""Recorded episodes of a bag as renderer snapshots (keepaway_sim.render), no rclpy.

Positions come from the simulator's field markers (visualization_msgs/MarkerArray on
/keepaway/field: namespaces keepers, takers, ball, region), episode bounds and outcomes from the
EpisodeSummary messages (transfer_tools.replay.schedule.episode_spans). A marker stamped t belongs
to the episode whose span (end - duration, end] holds t, at cycle (t - start) / 100 ms. Markers
carry no body angles: snapshots hold NaN there, so the renderer draws no heading.
"""
from __future__ import annotations

import os

import numpy as np

from transfer_tools.bag import BagError, BagReader
from transfer_tools.replay.schedule import CYCLE_NS, EpisodeSpan, episode_at, episode_spans

MARKER_TYPE = "visualization_msgs/msg/MarkerArray"
END_REASONS = {1: "ball_out", 2: "taken"}


def field_topics(reader: BagReader) -> list[str]:
    """The bag's MarkerArray topics."""
    return [t for t, info in reader.topics.items() if info.type_name == MARKER_TYPE]


def _stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _points(marker) -> np.ndarray:
    return np.array([[p.x, p.y] for p in marker.points], dtype=np.float64).reshape(-1, 2)


def snapshot_from_markers(markers, span: EpisodeSpan | None, sim_ns: int, episode: int,
                          last: bool) -> dict:
    """One renderer snapshot from a decoded MarkerArray (the field at simulated time sim_ns)."""
    by_ns = {m.ns: m for m in markers}
    missing = [ns for ns in ("keepers", "takers", "ball", "region") if ns not in by_ns]
    if missing:
        raise BagError(f"field markers without namespace(s) {missing}; not the simulator's")
    keepers, takers = _points(by_ns["keepers"]), _points(by_ns["takers"])
    ball = by_ns["ball"].pose.position
    start = span.start_ns if span is not None else sim_ns
    done = bool(last and span is not None)
    return {
        "keepers": keepers, "takers": takers, "ball": np.array([ball.x, ball.y]),
        "keeper_body": np.full(len(keepers), np.nan), "taker_body": np.full(len(takers), np.nan),
        "cycle": int(round((sim_ns - start) / CYCLE_NS)), "episode": episode, "done": done,
        "end_reason": END_REASONS.get(span.end_reason) if done else None,
        "region_size_m": 2.0 * float(np.abs(_points(by_ns["region"])).max()),
    }


def episode_frames(path: str | os.PathLike, episode: int) -> list[dict]:
    """Snapshots of one recorded episode, in time order; BagError if it is not in the bag."""
    reader = BagReader(path)
    topics = field_topics(reader)
    if not topics:
        raise BagError(f"{reader.path}: no field markers ({MARKER_TYPE} on /keepaway/field); "
                       "record the simulator's field topic")
    spans = episode_spans(reader)
    span = next((s for s in spans if s.episode == episode), None)
    found = []
    for m in reader.messages(topics[0]):
        if not m.message.markers:
            continue
        t = _stamp_ns(m.message.markers[0].header.stamp)
        if episode_at(spans, t) == episode:
            found.append((t, m.message.markers))
        elif span is not None and t > span.end_ns:
            break
    if not found:
        known = f"episodes {spans[0].episode}..{spans[-1].episode}" if spans else "no episodes"
        raise BagError(f"{reader.path}: no field markers of episode {episode} ({known} "
                       "finished in the bag)")
    return [snapshot_from_markers(markers, span, t, episode, i == len(found) - 1)
            for i, (t, markers) in enumerate(found)]


def frame_spacing_cycles(frames: list[dict]) -> int:
    """Cycles between consecutive frames (the simulator's --field-every), at least 1."""
    gaps = np.diff([f["cycle"] for f in frames])
    return max(1, int(np.median(gaps))) if gaps.size else 1
