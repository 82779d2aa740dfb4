"""Over ROS, seeded runs with hand-coded keepers give the in-process simulator's episodes."""
import pytest

from node_procs import reference_durations

pytestmark = pytest.mark.ros


def test_lockstep_matches_in_process_simulator(procs, policy_keepers):
    sim = procs.sim("--seed", "11", "--episodes", "20", "--mode", "lockstep",
                    "--decision-timeout", "10")
    end = sim.result(500)
    assert set(end["defaulted"].values()) == {0}, end["defaulted"]
    assert end["durations"] == reference_durations(11, 20)
    assert sum(end["received"].values()) > 0
    assert end["total_cycles"] == sum(end["durations"])


def test_realtime_cycles_and_lateness(procs, policy_keepers):
    sim = procs.sim("--seed", "12", "--episodes", "2", "--mode", "realtime", "--cycle-ms", "50")
    end = sim.result(500)
    assert end["episodes"] == 2 and end["total_cycles"] == sum(end["durations"])
    assert sum(end["received"].values()) > 0  # keepers answered within the 50 ms cycles
    lateness = end["lateness_ms"]
    assert lateness["cycles"] == end["total_cycles"]
    assert 0 <= lateness["p50"] <= lateness["p99"] <= lateness["max"]
    if set(end["defaulted"].values()) == {0}:  # every decision in time: the seeded episodes
        assert end["durations"] == reference_durations(12, 2)
