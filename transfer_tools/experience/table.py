"""Experience tables: keepaway_msgs/Experience tuples as numpy arrays, to/from rosbag2 bags.

Experience is a trajectory stream per agent (docs/architecture.md): each decision is
(state, action, reward since the agent's previous decision); the episode end is one terminal
tuple carrying the final reward. Terminal rows hold NaN states and action -1; rows without
Q-values hold NaN q_values.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from transfer_tools.bag import BagReader, BagWriter
from transfer_tools.errors import NoExperienceError, TransferError
from transfer_tools.experience.filter import select_tuples

EXPERIENCE_TYPE = "keepaway_msgs/msg/Experience"
TOPIC_RE = re.compile(r"^/keepaway/([^/]+)/experience$")


def experience_topic(agent: str) -> str:
    """`/keepaway/<agent>/experience`."""
    return f"/keepaway/{agent}/experience"


@dataclass(frozen=True)
class ExperienceTable:
    """N experience tuples of one task, in stream (log-time) order."""

    agent: np.ndarray  # (N,) str
    episode: np.ndarray  # (N,) int64
    cycle: np.ndarray  # (N,) int64, cycle within the episode
    stamp_ns: np.ndarray  # (N,) int64, simulated time of the tuple
    state: np.ndarray  # (N, n_state_vars) float64, NaN rows when terminal
    action: np.ndarray  # (N,) int64, -1 when terminal
    reward: np.ndarray  # (N,) int64, cycles since the agent's previous decision
    terminal: np.ndarray  # (N,) bool
    q_values: np.ndarray  # (N, n_actions) float64, NaN rows where none
    q_chosen: np.ndarray  # (N,) float64, NaN where none
    task: str  # e.g. "3v2"
    num_keepers: int
    num_takers: int
    region_size_m: float
    representation: np.ndarray  # (N,) str, the representation that acted

    def __len__(self) -> int:
        return len(self.episode)

    @property
    def decisions(self) -> np.ndarray:
        """Boolean mask of the non-terminal tuples."""
        return ~self.terminal

    @property
    def agents(self) -> list[str]:
        """Distinct agent ids, sorted."""
        return sorted(set(self.agent.tolist()))

    @property
    def n_episodes(self) -> int:
        """Distinct (agent, episode) trajectories' episode numbers."""
        return len(set(self.episode.tolist()))

    def select(self, mask: np.ndarray) -> "ExperienceTable":
        """The rows where mask is true (or the given row indices), order kept."""
        out = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = value[mask] if isinstance(value, np.ndarray) else value
        return ExperienceTable(**out)

    def equals(self, other: "ExperienceTable") -> bool:
        """Identical content (NaN equal to NaN)."""
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
                    return False
                same = np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
                if not same:
                    return False
            elif a != b:
                return False
        return True

    def summary(self) -> str:
        """One line: tuples, decisions, agents, episodes, task."""
        return (f"{len(self)} tuples ({int(self.decisions.sum())} decisions) from "
                f"{len(self.agents)} agents ({', '.join(self.agents)}), "
                f"{self.n_episodes} episodes, task {self.task}")


def task_name(n_keepers: int, n_takers: int) -> str:
    """`3v2`-style name."""
    return f"{n_keepers}v{n_takers}"


def _get(msg: Any, name: str) -> Any:
    return msg[name] if isinstance(msg, dict) else getattr(msg, name)


def from_messages(messages: Iterable[Any], source: str = "messages") -> ExperienceTable:
    """Experience messages (dicts or decoded objects) -> table; one task only."""
    rows = list(messages)
    if not rows:
        raise NoExperienceError(f"{source}: no experience tuples")
    tasks = {(int(_get(m, "num_keepers")), int(_get(m, "num_takers")),
              float(_get(m, "region_size_m"))) for m in rows}
    if len(tasks) > 1:
        raise TransferError(f"{source}: experience of several tasks {sorted(tasks)}; "
                            "filter by agent")
    ((n, m, size),) = tasks
    n_vars, n_act = 4 * n + 2 * m - 3, n
    state = np.full((len(rows), n_vars), np.nan)
    q = np.full((len(rows), n_act), np.nan)
    stamps = np.empty(len(rows), dtype=np.int64)
    bad: list[str] = []
    for i, msg in enumerate(rows):
        s, qv = _get(msg, "state"), _get(msg, "q_values")
        problem = _tuple_problem(msg, s, qv, n_act)
        if problem:
            bad.append(f"tuple {i} ({_get(msg, 'agent')}, episode {_get(msg, 'episode')}) "
                       f"{problem}")
            continue
        if len(s):
            if len(s) != n_vars:
                raise TransferError(f"{source}: tuple {i} has {len(s)} state variables, task "
                                    f"{task_name(n, m)} has {n_vars}")
            state[i] = s
        if len(qv):
            if len(qv) != n_act:
                raise TransferError(f"{source}: tuple {i} has {len(qv)} Q-values, task "
                                    f"{task_name(n, m)} has {n_act} actions")
            q[i] = qv
        stamp = _get(msg, "stamp")
        stamps[i] = int(_get(stamp, "sec")) * 1_000_000_000 + int(_get(stamp, "nanosec"))
    if bad:
        raise TransferError(f"{source}: {len(bad)} of {len(rows)} experience tuples are invalid "
                            f"(none used); first: {bad[0]}")
    col = lambda name, dtype: np.array([_get(r, name) for r in rows], dtype=dtype)  # noqa: E731
    return ExperienceTable(
        agent=col("agent", str), episode=col("episode", np.int64),
        cycle=col("cycle", np.int64), stamp_ns=stamps, state=state,
        action=col("action", np.int64), reward=col("reward", np.int64),
        terminal=col("terminal", bool), q_values=q, q_chosen=col("q_chosen", np.float64),
        task=task_name(n, m), num_keepers=n, num_takers=m, region_size_m=size,
        representation=col("representation", str))


def _tuple_problem(msg: Any, state, q_values, n_actions: int) -> str:
    """What makes a recorded tuple unusable (non-finite numbers, an action out of range), or ""."""
    terminal = bool(_get(msg, "terminal"))
    action, reward = int(_get(msg, "action")), int(_get(msg, "reward"))
    if not terminal and not 0 <= action < n_actions:
        return f"has action {action}, valid 0..{n_actions - 1}"
    if not terminal and not len(state):
        return "is a decision without a state"
    if len(state) and not np.isfinite(np.asarray(state, dtype=np.float64)).all():
        return "has a NaN or infinite state variable"
    if len(q_values) and not np.isfinite(np.asarray(q_values, dtype=np.float64)).all():
        return "has a NaN or infinite Q-value"
    if np.isinf(float(_get(msg, "q_chosen"))):
        return "has an infinite q_chosen"
    if reward < 0:
        return f"has a negative reward {reward}"
    return ""


def _floats(row: np.ndarray) -> list[float]:
    return [] if np.all(np.isnan(row)) else [float(v) for v in row]


def to_messages(table: ExperienceTable) -> list[dict[str, Any]]:
    """Table -> Experience message dicts (empty state/q_values where the row is NaN)."""
    out = []
    for i in range(len(table)):
        stamp = int(table.stamp_ns[i])
        out.append(dict(
            stamp=dict(sec=stamp // 1_000_000_000, nanosec=stamp % 1_000_000_000),
            agent=str(table.agent[i]), episode=int(table.episode[i]),
            cycle=int(table.cycle[i]), task=table.task, num_keepers=table.num_keepers,
            num_takers=table.num_takers, region_size_m=table.region_size_m,
            representation=str(table.representation[i]), state=_floats(table.state[i]),
            action=int(table.action[i]), reward=int(table.reward[i]),
            terminal=bool(table.terminal[i]), q_values=_floats(table.q_values[i]),
            q_chosen=float(table.q_chosen[i])))
    return out


def write_experience(path_or_writer: str | os.PathLike | BagWriter,
                     table: ExperienceTable, overwrite: bool = False) -> None:
    """Write a table to a bag on `/keepaway/<agent>/experience` (log time = stamp).

    A path (bag directory, or `.mcap` for a bare file) is written under a temporary name and
    renamed when complete; an existing bag is replaced only with `overwrite`.
    """
    own = not isinstance(path_or_writer, BagWriter)
    writer = BagWriter(path_or_writer, atomic=True, overwrite=overwrite) if own \
        else path_or_writer
    ok = False
    try:
        for msg in to_messages(table):
            stamp = msg["stamp"]["sec"] * 1_000_000_000 + msg["stamp"]["nanosec"]
            writer.write(experience_topic(msg["agent"]), msg, stamp, type_name=EXPERIENCE_TYPE)
        ok = True
    finally:
        if own:
            writer.close() if ok else writer.abort()


def experience_topics(reader: BagReader) -> dict[str, str]:
    """Agent id -> experience topic of a bag."""
    out = {}
    for topic, info in reader.topics.items():
        match = TOPIC_RE.match(topic)
        if match and info.type_name == EXPERIENCE_TYPE:
            out[match.group(1)] = topic
    return out


def read_experience(path: str | os.PathLike, agents: Iterable[str] | str | None = None,
                    episodes: tuple[int, int] | None = None,
                    last: int | None = None) -> ExperienceTable:
    """Experience of a bag: only `agents`, episodes first..last (inclusive), the last N tuples."""
    reader = BagReader(path)
    path = Path(path)
    found = experience_topics(reader)
    if not found:
        raise NoExperienceError(f"{path}: no experience topics (/keepaway/<agent>/experience "
                                f"of {EXPERIENCE_TYPE}); topics: {sorted(reader.topics)}")
    if isinstance(agents, str):
        agents = [agents]
    wanted = sorted(found) if agents is None else list(agents)
    missing = [a for a in wanted if a not in found]
    if missing:
        raise NoExperienceError(f"{path}: no experience of agent(s) {missing}; "
                                f"agents: {sorted(found)}")
    msgs = select_tuples([m.message for m in reader.messages([found[a] for a in wanted])],
                         episodes, last)
    if not msgs:
        raise NoExperienceError(f"{path}: no experience tuples match agents {wanted}, "
                                f"episodes {episodes}")
    return from_messages(msgs, str(path))


def episode_returns(table: ExperienceTable) -> np.ndarray:
    """Undiscounted return of every decision to its episode's end (Algorithm 2c, step 4).

    The return of decision i is the sum of the rewards of the later tuples of the same agent's
    episode, terminal reward included; NaN for terminal rows and for episodes whose terminal
    tuple is not in the table.
    """
    out = np.full(len(table), np.nan)
    groups: dict[tuple[str, int], list[int]] = {}
    for i, key in enumerate(zip(table.agent.tolist(), table.episode.tolist())):
        groups.setdefault(key, []).append(i)
    for rows in groups.values():
        rows = np.array(rows)
        ends = np.flatnonzero(table.terminal[rows])
        if ends.size == 0:
            continue
        rows = rows[: ends[0] + 1]
        rewards = table.reward[rows].astype(np.float64)
        later = np.concatenate([np.cumsum(rewards[::-1])[::-1][1:], [0.0]])
        decisions = ~table.terminal[rows]
        out[rows[decisions]] = later[decisions]
    return out


def concat(tables: list[ExperienceTable]) -> ExperienceTable:
    """Tables of the same task, one after the other."""
    if not tables:
        raise TransferError("no experience tables to join")
    first = tables[0]
    for t in tables[1:]:
        if (t.task, t.region_size_m) != (first.task, first.region_size_m):
            raise TransferError(f"cannot join experience of {t.task} with {first.task}")
    out = {}
    for f in fields(first):
        value = getattr(first, f.name)
        out[f.name] = (np.concatenate([getattr(t, f.name) for t in tables])
                       if isinstance(value, np.ndarray) else value)
    return ExperienceTable(**out)
