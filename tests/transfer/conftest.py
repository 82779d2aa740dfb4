"""Shared helpers of the transfer tests."""
from __future__ import annotations

from pathlib import Path

import pytest

from transfer_tools.bag import BagWriter, WriterParams

TOPIC = "/keepaway/keeper_0/experience"
TYPE = "keepaway_msgs/msg/Experience"


def experience_dict(i: int) -> dict:
    """A deterministic Experience message as a dict."""
    return dict(stamp=dict(sec=i // 10, nanosec=(i % 10) * 100_000_000), agent="keeper_0",
                episode=i // 7, cycle=i % 7, task="3v2", num_keepers=3, num_takers=2,
                region_size_m=20.0, representation="cmac", state=[float(i), 0.5 * i, -1.0],
                action=i % 3, reward=i % 5, terminal=False, q_values=[1.0, 2.0, 3.0],
                q_chosen=float(i))


def write_bag(path: Path, n: int, every: int | None = None) -> Path:
    """A bag of n Experience messages; with `every`, a chunk is finished every `every` messages."""
    params = WriterParams(chunk_size_bytes=1 << 30) if every else WriterParams()
    with BagWriter(path, params) as writer:
        writer.add_topic(TOPIC, TYPE)
        for i in range(n):
            writer.write(TOPIC, experience_dict(i), log_time_ns=i * 100_000_000)
            if every and (i + 1) % every == 0:
                writer.flush()
    return path


@pytest.fixture
def make_bag():
    """The `write_bag` helper as a fixture."""
    return write_bag


@pytest.fixture
def make_experience():
    """The `experience_dict` helper as a fixture."""
    return experience_dict


@pytest.fixture
def small_bag(tmp_path: Path) -> Path:
    """A finished bag of 50 messages in chunks of 10."""
    return write_bag(tmp_path / "small.mcap", 50, every=10)
