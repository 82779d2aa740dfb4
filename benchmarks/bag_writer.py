"""Bags (issues 12, 13): the recorder's write path and what a crash leaves, this writer vs others.

1. Cost of BagWriter.write for recorded raw CDR (a 157-byte AgentState, 512 KiB zstd chunks,
   metadata.yaml beside the file as the recorder writes it), per message, including the chunk
   work; with `--before DIR` (a checkout of an earlier commit) the earlier writer is timed in
   the same run, alternating.
2. Crash safety: the same messages written by mcap's public `Writer` and by BagWriter; the
   file is taken before the summary is written (a killed writer), one bit is flipped in its
   first chunk, and `recover` salvages what it can. mcap's Writer puts the schema and channel
   records inside the first chunk, so that chunk's damage loses every later message of its
   channels; BagWriter writes them outside chunks.
Run from the repository root: .venv/bin/python benchmarks/bag_writer.py [--before DIR]
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TIMING = r"""
import sys, time, tempfile, os
from pathlib import Path
from transfer_tools.bag import BagWriter, WriterParams
data = bytes(range(157))
n = int(sys.argv[1])
with tempfile.TemporaryDirectory() as tmp:
    kw = {"with_metadata": True} if "with_metadata" in BagWriter.__init__.__code__.co_varnames \
        else {}
    w = BagWriter(Path(tmp) / "b.mcap", WriterParams(), **kw)
    w.add_topic("/keepaway/keeper_0/state", "keepaway_msgs/msg/AgentState")
    t0 = time.perf_counter()
    for i in range(n):
        w.write("/keepaway/keeper_0/state", data, i, i)
    w.close()
    print((time.perf_counter() - t0) / n * 1e6)
"""


def time_writer(root: Path, n: int) -> float:
    env = dict(os.environ, PYTHONPATH=str(root))
    out = subprocess.run([sys.executable, "-c", TIMING, str(n)], env=env, cwd=root,
                         capture_output=True, text=True, check=True)
    return float(out.stdout.strip())


def crash_safety(n: int) -> dict[str, tuple[int, int]]:
    """Writer -> (written, recovered after a flip in chunk 1 of a killed file)."""
    from mcap.writer import CompressionType, Writer

    from transfer_tools.bag import BagWriter, WriterParams, recover, schema_text
    from transfer_tools.bag.qos import qos_yaml
    topic, type_name = "/keepaway/keeper_0/state", "keepaway_msgs/msg/AgentState"
    data = bytes(range(157))
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for name in ("mcap.Writer", "BagWriter"):
            path = tmp / f"{name}.mcap"
            if name == "mcap.Writer":
                f = open(path, "wb")
                w = Writer(f, chunk_size=16 * 1024, compression=CompressionType.ZSTD)
                w.start(profile="ros2", library="bench")
                sid = w.register_schema(type_name, "ros2msg", schema_text(type_name).encode())
                cid = w.register_channel(topic, "cdr", sid,
                                         {"offered_qos_profiles": qos_yaml(),
                                          "topic_type_hash": ""})
                for i in range(n):
                    w.add_message(cid, i, data, i)
                w.flush()
                f.close()  # killed before finish(): no summary
            else:
                w = BagWriter(path, WriterParams(chunk_size_bytes=16 * 1024))
                w.add_topic(topic, type_name)
                for i in range(n):
                    w.write(topic, data, i)
                w.flush()
                w.abort()  # killed before close(): no summary
            full = path.read_bytes()
            first = 8  # walk the records to the first chunk
            while full[first] != 0x06:
                first += 9 + int.from_bytes(full[first + 1:first + 9], "little")
            length = int.from_bytes(full[first + 1:first + 9], "little")
            damaged = bytearray(full)
            damaged[first + 9 + length // 2] ^= 0x10
            path.write_bytes(bytes(damaged))
            try:
                got = recover(path, tmp / f"{name}.recovered.mcap").messages
            except Exception:  # noqa: BLE001  (nothing recoverable)
                got = 0
            out[name] = (n, got)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, help="checkout of the writer to compare with")
    ap.add_argument("--messages", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    root = Path(__file__).resolve().parents[1]
    print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, load average {os.getloadavg()[0]:.1f}")
    rows = {"this writer": []}
    if args.before:
        rows["before"] = []
    for _ in range(args.repeats):
        for name in rows:
            rows[name].append(time_writer(root if name == "this writer" else args.before,
                                          args.messages))
    print("\n| BagWriter.write, 157-byte raw CDR | us per message (median) | runs |")
    print("|---|---|---|")
    for name, values in rows.items():
        values = sorted(values)
        print(f"| {name} | {values[len(values) // 2]:.1f} | "
              + ", ".join(f"{v:.1f}" for v in values) + " |")
    print("\n| killed writer, one bit flipped in chunk 1 | messages written | recovered |")
    print("|---|---|---|")
    for name, (written, got) in crash_safety(20_000).items():
        print(f"| {name} | {written} | {got} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
