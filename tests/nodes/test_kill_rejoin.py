"""A keeper killed mid-episode: lockstep goes on (timeout), and the keeper restarted rejoins."""
import pytest

pytestmark = pytest.mark.ros


def test_killed_keeper_times_out_and_restarted_keeper_rejoins(procs):
    keepers = procs.keepers("--policy", "hand_coded")
    sim = procs.sim("--seed", "4", "--hours", "10", "--decision-timeout", "3")
    sim.wait_until(lambda: len(sim.episodes) >= 5, 400, "5 episodes")
    keepers[1].kill()
    keepers[1].wait()
    killed_at = len(sim.episodes)
    sim.wait_until(lambda: sim.episodes[-1]["defaulted"]["keeper_1"] > 0
                   and len(sim.episodes) >= killed_at + 5, 400,
                   "keeper_1 to miss decisions while the game goes on")
    received = sim.episodes[-1]["received"]["keeper_1"]
    procs.keeper(1, "--policy", "hand_coded")
    sim.wait_until(lambda: sim.episodes[-1]["received"]["keeper_1"] > received + 20, 400,
                   "the restarted keeper_1 to decide")
    defaulted = sim.episodes[-1]["defaulted"]
    episodes = len(sim.episodes)
    sim.wait_until(lambda: len(sim.episodes) >= episodes + 5, 400, "5 more episodes")
    end = sim.interrupt()
    assert end["defaulted"]["keeper_1"] == defaulted["keeper_1"] > 0  # none missed since
    assert end["defaulted"]["keeper_0"] == end["defaulted"]["keeper_2"] == 0
    assert end["received"]["keeper_1"] > received + 20
