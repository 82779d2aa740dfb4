"""The test network: hosts reach each other over their own stacks, nothing else, no leftovers."""
import subprocess
import sys

import pytest

import netns

ECHO = r"""
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind((sys.argv[1], 9999)); s.settimeout(60)
print("ready", flush=True)
data, addr = s.recvfrom(100)
s.sendto(data, addr)
"""
ASK = r"""
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.settimeout(10)
s.sendto(b"ping", (sys.argv[1], 9999))
print(s.recvfrom(100)[0].decode())
"""


def _echo(a, b) -> str:
    server = subprocess.Popen(b.command([sys.executable, "-c", ECHO, b.address]),
                              stdout=subprocess.PIPE, text=True)
    try:
        assert server.stdout.readline().strip() == "ready"
        res = subprocess.run(a.command([sys.executable, "-c", ASK, b.address]),
                             capture_output=True, text=True, timeout=60)
        return res.stdout.strip() or res.stderr.strip().splitlines()[-1]
    finally:
        server.kill()
        server.wait()
        server.stdout.close()


def _links() -> str:
    return subprocess.run(["ip", "-o", "link"], capture_output=True, text=True).stdout


def test_hosts_talk_over_the_bridge_and_the_hub():
    links_before = _links()
    with netns.TestNetwork(3) as net:
        a, _, c = net.hosts
        assert a.address != c.address and a.address.rsplit(".", 1)[0] == net.subnet
        assert _echo(a, c) == "ping"
        assert net.set_link(delay_ms=1.0) in ("netem", "hub")
        assert _echo(c, a) == "ping"
        assert net.set_link() == "bridge"
        assert _echo(a, c) == "ping"
        names = net.namespaces()
    assert _links() == links_before  # no link was added to, or left in, the machine's stack
    listed = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    assert not any(n in listed for n in names)


def test_a_failed_set_up_removes_what_it_made(monkeypatch):
    made = []
    real = netns.TestNetwork._add_host

    def failing(self, tag, i):
        if i == 1:
            made.extend(self.namespaces())
            raise RuntimeError("boom")
        return real(self, tag, i)

    monkeypatch.setattr(netns.TestNetwork, "_add_host", failing)
    with pytest.raises(RuntimeError, match="boom"):
        netns.TestNetwork(3)
    listed = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    assert made and not any(n in listed for n in made)
