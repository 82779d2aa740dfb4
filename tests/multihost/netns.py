"""Test hosts on one machine: Linux network namespaces joined by veth pairs to a bridge.

Each host is a namespace with loopback up and one interface `eth0` in a private test subnet; the
bridge lives in a namespace of its own, so no address, route or link is added to the machine's
own network stack and traffic only flows between the hosts. Delay and loss come from `tc netem`
on each host's egress (a packet crosses one egress, so the delay set is the one-way delay).
Needs root and iproute2 (`ip`, `tc`). Everything is removed by `close()` (also at interpreter
exit), and namespaces left by an earlier run that died are removed on start.
"""
from __future__ import annotations

import atexit
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

PREFIX = "kpw"  # every namespace this harness makes starts with this
HUB = Path(__file__).with_name("hub.py")


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, check=check)


def available() -> str | None:
    """None when namespaces can be made here, else the reason they cannot."""
    if os.geteuid() != 0:
        return "network namespaces need root"
    for tool in ("ip", "tc", "bridge"):
        if shutil.which(tool) is None:
            return f"'{tool}' not found (Debian: apt-get install iproute2)"
    probe = f"{PREFIX}probe{os.getpid()}"
    res = _ip("netns", "add", probe, check=False)
    if res.returncode != 0:
        return f"ip netns add failed: {res.stderr.strip()}"
    _ip("netns", "del", probe, check=False)
    return None


@cache
def netem_available() -> bool:
    """Whether this kernel has the netem qdisc (some minimal kernels do not)."""
    probe = f"{PREFIX}{os.getpid()}-netem"
    _ip("netns", "add", probe, check=False)
    try:
        _ip("-n", probe, "link", "add", "a", "type", "veth", "peer", "name", "b", check=False)
        res = subprocess.run(["tc", "-n", probe, "qdisc", "add", "dev", "a", "root", "netem",
                              "delay", "1ms"], capture_output=True)
        return res.returncode == 0
    finally:
        _ip("netns", "del", probe, check=False)


def remove_stale() -> None:
    """Remove namespaces of this harness whose creating process no longer runs."""
    res = _ip("netns", "list", check=False)
    for line in res.stdout.splitlines():
        name = line.split()[0] if line.split() else ""
        if not name.startswith(PREFIX):
            continue
        owner = name[len(PREFIX):].split("-")[0]
        if owner.isdigit() and not os.path.exists(f"/proc/{owner}"):
            _ip("netns", "del", name, check=False)


@dataclass(frozen=True)
class Host:
    """One test host: its namespace and its address on the test subnet."""

    name: str
    netns: str
    address: str

    def command(self, argv: list[str]) -> list[str]:
        """argv run inside this host's network namespace (as it is for the LOCAL host)."""
        return ["ip", "netns", "exec", self.netns, *argv] if self.netns else list(argv)


LOCAL = Host("local", "", "127.0.0.1")
"""The machine itself: a one-host run in its own network stack, for comparison."""


class TestNetwork:
    """`n` hosts h0..h{n-1} on one bridged /24 subnet (10.<a>.<b>.0/24 made for this run)."""

    def __init__(self, n: int, subnet: str | None = None):
        if not 1 <= n <= 200:
            raise ValueError(f"hosts must be 1..200, got {n}")
        remove_stale()
        tag = f"{PREFIX}{os.getpid()}-{id(self) % 10000}"
        pid = os.getpid()
        self.subnet = subnet or f"10.{200 + pid % 50}.{(pid // 50) % 250}"
        self.switch = f"{tag}-sw"
        self.hosts: list[Host] = []
        self._hub: subprocess.Popen | None = None
        self._closed = False
        atexit.register(self.close)
        try:
            _ip("netns", "add", self.switch)
            _ip("-n", self.switch, "link", "set", "lo", "up")
            _ip("-n", self.switch, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0")
            _ip("-n", self.switch, "link", "set", "br0", "up")
            for i in range(n):
                self.hosts.append(self._add_host(tag, i))
        except BaseException:
            self.close()
            raise

    def _add_host(self, tag: str, i: int) -> Host:
        ns = f"{tag}-h{i}"
        _ip("netns", "add", ns)
        _ip("-n", ns, "link", "set", "lo", "up")
        _ip("-n", ns, "link", "add", "eth0", "type", "veth", "peer", "name", f"p{i}",
            "netns", self.switch)
        address = f"{self.subnet}.{i + 1}"
        _ip("-n", ns, "addr", "add", f"{address}/24", "dev", "eth0")
        _ip("-n", ns, "link", "set", "eth0", "up")
        # DDS discovery multicasts to 239.255.0.1: route all multicast onto the test subnet
        _ip("-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0")
        _ip("-n", self.switch, "link", "set", f"p{i}", "master", "br0")
        _ip("-n", self.switch, "link", "set", f"p{i}", "up")
        return Host(f"h{i}", ns, address)

    def set_link(self, delay_ms: float = 0.0, loss_pct: float = 0.0, seed: int = 0) -> str:
        """One-way delay and random loss between every two hosts (0, 0: the plain bridge).

        Uses `tc netem` on each host's egress where the kernel has it, else the user-space
        hub (hub.py) in place of the bridge. Returns which: "bridge", "netem" or "hub"."""
        self._stop_hub()
        for h in self.hosts:
            subprocess.run(["tc", "-n", h.netns, "qdisc", "del", "dev", "eth0", "root"],
                           capture_output=True)
        if delay_ms <= 0 and loss_pct <= 0:
            return "bridge"
        if netem_available():
            for h in self.hosts:
                subprocess.run(["tc", "-n", h.netns, "qdisc", "add", "dev", "eth0", "root",
                                "netem", "delay", f"{delay_ms}ms", "loss", f"{loss_pct}%",
                                "limit", "100000"], check=True, capture_output=True, text=True)
            return "netem"
        ports = [f"p{i}" for i in range(len(self.hosts))]
        for port in ports:
            _ip("-n", self.switch, "link", "set", port, "nomaster")
            _ip("-n", self.switch, "link", "set", port, "promisc", "on")
        self._hub = subprocess.Popen(
            ["ip", "netns", "exec", self.switch, sys.executable, str(HUB), "--ports", *ports,
             "--delay-ms", str(delay_ms), "--loss-pct", str(loss_pct), "--seed", str(seed)],
            stdout=subprocess.PIPE, text=True)
        line = self._hub.stdout.readline()
        if line.strip() != "ready":
            self._stop_hub()
            raise RuntimeError(f"the link hub did not start: {line!r}")
        return "hub"

    def _stop_hub(self) -> None:
        hub, self._hub = self._hub, None
        if hub is None:
            return
        hub.terminate()
        try:
            hub.wait(10)
        except subprocess.TimeoutExpired:
            hub.kill()
            hub.wait()
        hub.stdout.close()
        for i in range(len(self.hosts)):
            _ip("-n", self.switch, "link", "set", f"p{i}", "master", "br0", check=False)

    def set_multicast(self, on: bool) -> None:
        """Let the bridge carry multicast, or not (a network without it): DDS sends its
        multicast out of the interface whatever the routes say, so it is the switch that
        stops it (per-port `mcast_flood`; broadcast, and so ARP, still flows)."""
        for i in range(len(self.hosts)):
            subprocess.run(["bridge", "-n", self.switch, "link", "set", "dev", f"p{i}",
                            "mcast_flood", "on" if on else "off"], check=True,
                           capture_output=True, text=True)

    def namespaces(self) -> list[str]:
        return [self.switch, *(h.netns for h in self.hosts)]

    def close(self) -> None:
        """Delete every namespace (their links go with them); safe to call twice."""
        if self._closed:
            return
        self._closed = True
        self._stop_hub()
        for ns in reversed(self.namespaces()):
            _ip("netns", "del", ns, check=False)

    def __enter__(self) -> "TestNetwork":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
