"""Lockstep throughput and realtime lateness with the nodes on separate hosts (issue 15).

Hosts are network namespaces on this machine (tests/multihost/netns.py; needs root and
iproute2): simulator on h0, three learning cmac keepers on h1-h3, the recorder on h4. Each
link condition (plain bridge; the user-space hub with 0, 1 and 5 ms one-way delay; 1 % loss)
runs one lockstep and one realtime run; the one-host run (every node on this machine's own
stack) is the reference. Prints a Markdown table for docs/benchmarks.md and docs/deployment.md.

    sudo .venv/bin/python benchmarks/multihost.py [--lockstep-hours 0.05] [--realtime-hours 0.01]
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests"), str(ROOT / "tests" / "multihost"), str(ROOT / "tests" / "nodes")]

CONDITIONS = [  # name, delay ms, loss %, on hosts
    ("one host", 0.0, 0.0, False),
    ("bridge", 0.0, 0.0, True),
    ("hub 0 ms", 0.001, 0.0, True),
    ("hub 1 ms", 1.0, 0.0, True),
    ("hub 5 ms", 5.0, 0.0, True),
    ("hub 1 % loss", 0.0, 1.0, True),
]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--lockstep-hours", type=float, default=0.05)
    p.add_argument("--realtime-hours", type=float, default=0.01)
    p.add_argument("--seed", type=int, default=3)
    a = p.parse_args(argv)
    import ros_domain
    import netns
    from graph import Placement, run_graph
    from hosts import HostProcesses, ros_env
    why = netns.available()
    if why:
        print(f"multihost benchmark: {why}", file=sys.stderr)
        return 2
    ros_domain.claim_for_this_run()
    keeper_args = ["--representation", "cmac", "--seed", str(a.seed)]
    rows = []
    with netns.TestNetwork(5) as net, tempfile.TemporaryDirectory() as tmp:
        h = net.hosts
        spread = Placement(h[0], (h[1], h[2], h[3]), h[4])
        local = Placement(netns.LOCAL, (netns.LOCAL,) * 3, netns.LOCAL)
        for name, delay, loss, on_hosts in CONDITIONS:
            link = net.set_link(delay, loss, seed=a.seed) if on_hosts else "loopback"
            env = ros_env(net, "multicast") if on_hosts else dict(os.environ)
            where = spread if on_hosts else local
            figures = {}
            for mode, hours in (("lockstep", a.lockstep_hours), ("realtime", a.realtime_hours)):
                logs = Path(tmp) / f"{name}-{mode}".replace(" ", "_")
                logs.mkdir()
                procs = HostProcesses(logs, env)
                try:
                    figures[mode] = run_graph(
                        procs, where, ["--seed", str(a.seed), "--mode", mode, "--hours",
                                       str(hours), "--decision-timeout", "5"],
                        keeper_args, bag=logs / "run")
                finally:
                    procs.close()
            ls, rt = figures["lockstep"], figures["realtime"]
            lat = rt["lateness_ms"]
            rows.append((name, link, ls["cycles_per_s"], sum(ls["defaulted"].values()),
                         lat["p50"], lat["p99"], lat["max"], sum(rt["defaulted"].values())))
            print(f"{name}: lockstep {ls['cycles_per_s']:.0f} cycles/s, realtime p99 "
                  f"{lat['p99']:.2f} ms", file=sys.stderr, flush=True)
        net.set_link()
    print(f"\n{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {platform.node()}, "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; lockstep "
          f"{a.lockstep_hours} h, realtime {a.realtime_hours} h per condition\n")
    print("| condition | link | lockstep cycles/s | lockstep defaulted | realtime lateness p50 "
          "/ p99 / max (ms) | realtime defaulted |")
    print("|---|---|---|---|---|---|")
    for name, link, cps, dl, p50, p99, mx, dr in rows:
        print(f"| {name} | {link} | {cps:.0f} | {dl} | {p50:.2f} / {p99:.2f} / {mx:.1f} | {dr} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
