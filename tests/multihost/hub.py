"""A user-space Ethernet hub with one-way delay and random loss, for kernels without `netem`.

Run inside the switch namespace of a TestNetwork (netns.py) with the hosts' switch-side ports
taken off the bridge: every frame that arrives on one port is sent out of every other port
`--delay-ms` later, unless dropped with probability `--loss-pct`/100 (seeded, so a run is
repeatable). Frames cross the hub once, so the delay is the one-way delay between two hosts.
Prints "ready" when its sockets are open; ends on SIGTERM/SIGINT.
"""
from __future__ import annotations

import argparse
import heapq
import os
import random
import select
import signal
import socket
import sys
import time

ETH_P_ALL = 0x0003


def _sum16(data: bytes) -> int:
    if len(data) % 2:
        data += b"\0"
    total = sum(memoryview(data).cast("H"))
    while total >> 16:
        total = (total & 0xFFFF) + (total >> 16)
    return total


def finish_checksum(frame: bytes) -> bytes:
    """The frame with a valid transport checksum: veth leaves it for the receiver's hardware
    (checksum offload), and a frame re-sent from a packet socket is not fixed up again.
    IPv4 UDP gets checksum 0 ("none", valid for IPv4); IPv4 TCP gets its checksum computed."""
    if len(frame) < 34 or frame[12:14] != b"\x08\x00":
        return frame
    ihl = (frame[14] & 0x0F) * 4
    proto = frame[23]
    if int.from_bytes(frame[20:22], "big") & 0x1FFF:  # not the first fragment
        return frame
    start = 14 + ihl
    if proto == 17 and len(frame) >= start + 8:
        return frame[:start + 6] + b"\0\0" + frame[start + 8:]
    if proto == 6 and len(frame) >= start + 20:
        total = int.from_bytes(frame[16:18], "big")
        seg = bytearray(frame[start:14 + total])
        seg[16:18] = b"\0\0"
        pseudo = frame[26:34] + bytes([0, 6]) + len(seg).to_bytes(2, "big")
        csum = ~_sum16(pseudo + bytes(seg)) & 0xFFFF
        # memoryview("H") sums native-endian words: swap back to network order on little-endian
        if sys.byteorder == "little":
            csum = ((csum & 0xFF) << 8) | (csum >> 8)
        seg[16:18] = csum.to_bytes(2, "big")
        return frame[:start] + bytes(seg) + frame[14 + total:]
    return frame


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="hub", description=__doc__.splitlines()[0])
    p.add_argument("--ports", nargs="+", required=True)
    p.add_argument("--delay-ms", type=float, default=0.0)
    p.add_argument("--loss-pct", type=float, default=0.0)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args(argv)
    rng = random.Random(a.seed)
    delay = a.delay_ms / 1000.0
    loss = a.loss_pct / 100.0
    socks = []
    for name in a.ports:
        s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.htons(ETH_P_ALL))
        s.bind((name, 0))
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        s.setblocking(False)
        socks.append(s)
    try:  # wake on time on a busy machine: the delay is the point of this process
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(10))
    except (AttributeError, PermissionError, OSError):
        pass
    running = [True]

    def stop(*_):
        running[0] = False

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    queue: list[tuple[float, int, int, bytes]] = []
    seq = 0
    forwarded = dropped = 0
    print("ready", flush=True)
    while running[0]:
        now = time.monotonic()
        while queue and queue[0][0] <= now:
            _, _, src, frame = heapq.heappop(queue)
            for j, s in enumerate(socks):
                if j != src:
                    try:
                        s.send(frame)
                    except OSError:
                        pass
            forwarded += 1
        timeout = 0.05 if not queue else max(0.0, queue[0][0] - now)
        ready, _, _ = select.select(socks, [], [], timeout)
        for s in ready:
            src = socks.index(s)
            while True:
                try:
                    frame, addr = s.recvfrom(65535)
                except BlockingIOError:
                    break
                if addr[2] == socket.PACKET_OUTGOING:
                    continue  # our own transmission seen on the way out
                if loss and rng.random() < loss:
                    dropped += 1
                    continue
                seq += 1
                heapq.heappush(queue, (time.monotonic() + delay, seq, src,
                                               finish_checksum(frame)))
    print(f"forwarded {forwarded} dropped {dropped}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
