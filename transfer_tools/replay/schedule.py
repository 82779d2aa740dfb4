"""What a replay publishes and when: a bag's messages in recorded order, timed by simulated time.

Pure (no rclpy). `plan_replay` checks the options against the bag; `schedule` yields the chosen
messages (raw CDR) with their simulated time and episode; `Pacer` turns simulated time into
wall-clock deadlines at `rate` x the recorded pace (or none: as fast as possible), with pause.

A message's simulated time is that of the latest /clock message before it in the bag (messages
before the first /clock get the first one's time); a bag without /clock is timed by log time.
Its episode is its own `episode` field where its type has one, else the episode whose span
(from the EpisodeSummary messages: (end - duration, end] in cycles) holds its simulated time.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Iterator, NamedTuple

from transfer_tools.bag import BagError, BagReader

CLOCK_TOPIC = "/clock"
CLOCK_TYPE = "rosgraph_msgs/msg/Clock"
SUMMARY_TYPE = "keepaway_msgs/msg/EpisodeSummary"
CYCLE_NS = 100_000_000  # one Keepaway cycle of simulated time
_EPISODE_FIELD = re.compile(r"^\s*uint32\s+episode\b", re.MULTILINE)


@dataclass(frozen=True)
class ReplayOptions:
    """Which part of a bag to replay (every field optional; None = no bound)."""

    topics: tuple[str, ...] = ()  # exact topics to replay; () = every topic of the bag
    skip_topics: tuple[str, ...] = ()  # topics left out (e.g. types not installed)
    start_s: float | None = None  # first simulated time, s (inclusive)
    end_s: float | None = None  # last simulated time, s (inclusive)
    first_episode: int | None = None  # first episode (inclusive)
    last_episode: int | None = None  # last episode (inclusive)


class Scheduled(NamedTuple):
    """One message to publish: where it was in the bag, what, and its simulated time/episode."""

    index: int  # position among the messages read (replayed topics and /clock), from 0
    topic: str
    type_name: str  # pkg/msg/Type
    data: bytes  # the recorded CDR bytes
    sim_ns: int  # simulated time (ns)
    episode: int  # episode number; -1 where unknown


@dataclass(frozen=True)
class EpisodeSpan:
    """One finished episode of a bag, from its EpisodeSummary."""

    episode: int
    start_ns: int  # simulated time of its first state (cycle 0)
    end_ns: int  # simulated time of its last cycle
    duration_cycles: int
    end_reason: int  # EpisodeSummary.END_*


@dataclass(frozen=True)
class ReplayPlan:
    """Checked options: the bag, the topics to publish (bag order) and the episode spans."""

    reader: BagReader
    options: ReplayOptions
    topics: dict[str, str]  # topic -> pkg/msg/Type, only those replayed
    clock_timed: bool  # simulated time from /clock (else from log time)
    spans: list[EpisodeSpan]
    total: int  # messages of the replayed topics in the whole bag (before time/episode bounds)


def episode_spans(reader: BagReader) -> list[EpisodeSpan]:
    """The finished episodes of a bag, by episode number, from its EpisodeSummary topics."""
    topics = [t for t, info in reader.topics.items() if info.type_name == SUMMARY_TYPE]
    spans = {}
    for m in reader.messages(topics) if topics else ():
        s = m.message
        end = int(s.stamp.sec) * 1_000_000_000 + int(s.stamp.nanosec)
        spans[int(s.episode)] = EpisodeSpan(int(s.episode), end - int(s.duration_cycles)
                                            * CYCLE_NS, end, int(s.duration_cycles),
                                            int(s.end_reason))
    return [spans[k] for k in sorted(spans)]


def episode_at(spans: list[EpisodeSpan], sim_ns: int) -> int:
    """The episode whose span [start, end] holds sim_ns (the earlier one where an end and the
    next start meet, as in bags of before the end cycle was stamped apart); after the last one:
    the next; else -1."""
    for span in spans:
        if span.start_ns <= sim_ns <= span.end_ns:
            return span.episode
    if spans and sim_ns > spans[-1].end_ns:
        return spans[-1].episode + 1
    return -1


def plan_replay(reader: BagReader, options: ReplayOptions) -> ReplayPlan:
    """Check the options against the bag; BagError (one line) when they do not fit it."""
    o = options
    info = reader.topics
    missing = [t for t in o.topics if t not in info]
    if missing:
        raise BagError(f"{reader.path}: no topic {', '.join(missing)} in the bag; topics: "
                       f"{', '.join(sorted(info))}")
    for lo, hi, what in ((o.start_s, o.end_s, "simulated time"),
                         (o.first_episode, o.last_episode, "episode")):
        if lo is not None and hi is not None and lo > hi:
            raise BagError(f"{reader.path}: empty {what} range {lo}..{hi}")
    chosen = [t for t in (o.topics or info) if t not in o.skip_topics]
    topics = {t: info[t].type_name for t in sorted(chosen)}
    clock = info.get(CLOCK_TOPIC)
    clock_timed = clock is not None and clock.type_name == CLOCK_TYPE and clock.message_count > 0
    by_episode = o.first_episode is not None or o.last_episode is not None
    spans = episode_spans(reader) if by_episode else []
    if by_episode and not spans:
        lacking = [t for t, ty in topics.items() if not _has_episode_field(reader, ty)]
        if lacking:
            raise BagError(f"{reader.path}: episode bounds need the episode summaries "
                           f"(/keepaway/episodes) for {', '.join(lacking)}; the bag has none")
    total = sum(info[t].message_count for t in topics)
    return ReplayPlan(reader, o, topics, clock_timed, spans, total)


def _has_episode_field(reader: BagReader, type_name: str) -> bool:
    text = reader.schema_text(type_name)
    if text is None:
        return False
    main = text.split("\n" + "=" * 80, 1)[0]
    return bool(_EPISODE_FIELD.search(main))


def schedule(plan: ReplayPlan) -> Iterator[Scheduled]:
    """The plan's messages in bag order with simulated time and episode, bounds applied."""
    o, reader = plan.options, plan.reader
    by_episode = o.first_episode is not None or o.last_episode is not None
    lo_ns = -math.inf if o.start_s is None else round(o.start_s * 1e9)
    hi_ns = math.inf if o.end_s is None else round(o.end_s * 1e9)
    lo_ep = -math.inf if o.first_episode is None else o.first_episode
    hi_ep = math.inf if o.last_episode is None else o.last_episode
    own_episode = {ty: _has_episode_field(reader, ty) for ty in set(plan.topics.values())}
    wanted = list(plan.topics)
    read = wanted if not plan.clock_timed or CLOCK_TOPIC in plan.topics \
        else [*wanted, CLOCK_TOPIC]
    clock_ns: int | None = None
    waiting: list = []  # messages before the first /clock
    decoders = {}

    def emit(index, m, sim_ns) -> Iterator[Scheduled]:
        if not lo_ns <= sim_ns <= hi_ns:
            return
        episode = -1
        if by_episode:
            episode = (_episode_field(reader, decoders, m) if own_episode[m.type_name]
                       else episode_at(plan.spans, sim_ns))
            if not lo_ep <= episode <= hi_ep:
                return
        elif plan.spans:
            episode = episode_at(plan.spans, sim_ns)
        yield Scheduled(index, m.topic, m.type_name, m.data, sim_ns, episode)

    index = -1
    for m in reader.messages(read, decode=False):
        index += 1
        if plan.clock_timed and m.topic == CLOCK_TOPIC:
            clock_ns = clock_time_ns(m.data)
            for i, w in waiting:
                yield from emit(i, w, clock_ns)
            waiting = []
            if CLOCK_TOPIC not in plan.topics:
                continue
        if not plan.clock_timed:
            yield from emit(index, m, m.log_time_ns)
        elif clock_ns is None:
            waiting.append((index, m))
        else:
            yield from emit(index, m, clock_ns)
    for i, w in waiting:  # only if the summary counted /clock messages that are not there
        yield from emit(i, w, w.log_time_ns)


def clock_time_ns(data: bytes) -> int:
    """The time of a serialized rosgraph_msgs/Clock (CDR: 4-byte header, int32 sec, uint32 ns)."""
    order = "little" if data[1] == 1 else "big"
    sec = int.from_bytes(data[4:8], order, signed=True)
    return sec * 1_000_000_000 + int.from_bytes(data[8:12], order)


def _episode_field(reader: BagReader, decoders: dict, m) -> int:
    return int(reader.decode(m.type_name, m.data).episode)


class Pacer:
    """Wall-clock deadlines for simulated times: `rate` x the recorded pace, or fast (rate None).

    The first simulated time given after `restart` is due at once; pausing shifts every later
    deadline by the time spent paused. Times are passed in (seconds), so it is testable.
    """

    def __init__(self, rate: float | None):
        if rate is not None and not rate > 0:
            raise ValueError(f"rate must be > 0, got {rate}")
        self.rate = rate
        self.paused_at: float | None = None
        self.restart()

    def restart(self) -> None:
        """Start a new pass: the next simulated time anchors the schedule."""
        self._anchor: tuple[int, float] | None = None

    @property
    def paused(self) -> bool:
        return self.paused_at is not None

    def wait_s(self, sim_ns: int, now: float) -> float:
        """Seconds until sim_ns is due (0: publish now; inf while paused)."""
        if self.paused:
            return math.inf
        if self.rate is None:
            return 0.0
        if self._anchor is None:
            self._anchor = (sim_ns, now)
        sim0, wall0 = self._anchor
        return max(0.0, wall0 + (sim_ns - sim0) / 1e9 / self.rate - now)

    def pause(self, now: float) -> bool:
        """Pause (False if already paused)."""
        if self.paused:
            return False
        self.paused_at = now
        return True

    def resume(self, now: float) -> bool:
        """Resume, shifting the schedule by the pause (False if not paused)."""
        if not self.paused:
            return False
        if self._anchor is not None:
            sim0, wall0 = self._anchor
            self._anchor = (sim0, wall0 + now - self.paused_at)
        self.paused_at = None
        return True


@dataclass
class ReplayProgress:
    """Counts of one replay: messages, the latest simulated time and episode, episode ends."""

    messages: int = 0
    sim_ns: int = 0
    episode: int = -1
    episode_ends: int = 0
    passes: int = 0

    def add(self, item: Scheduled) -> None:
        self.messages += 1
        self.sim_ns = item.sim_ns
        self.episode = max(self.episode, item.episode)
        if item.type_name == SUMMARY_TYPE:
            self.episode_ends += 1

    def line(self) -> str:
        """One progress line."""
        episode = f", episode {self.episode}" if self.episode >= 0 else ""
        return (f"{self.messages} messages, simulated time {self.sim_ns / 1e9:.1f} s{episode}, "
                f"{self.episode_ends} episode ends")
