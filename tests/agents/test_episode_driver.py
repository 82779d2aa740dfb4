"""The one in-process episode driver (keeper_agents/episode_driver.py): who decides, the step,
the end-of-episode update, stopping; and KeeperTeam, the SmdpKeeper protocol on top of it."""
import numpy as np

from keeper_agents.episode_driver import KeeperTeam, drive, play_cycle
from keepaway_sim import KeepawayGame, TaskConfig, make_policy


class Spy:
    """Hand-coded keepers that log every call the driver makes."""

    def __init__(self, game, task):
        self.game, self.policy = game, make_policy("hand_coded", task, 0)
        self.decisions, self.ends = [], []

    def decide(self, k, state, reward):
        g = self.game
        assert k in g.deciding_keepers()
        np.testing.assert_array_equal(state, g.state(k))
        assert reward == g.reward_since_decision(k)
        self.decisions.append((g.episode, g.cycle, k))
        return int(self.policy(state))

    def end_episode(self, game, cycles):
        assert game is self.game and game.cycle == cycles
        self.ends.append((game.episode, cycles))


def test_due_keepers_decide_each_cycle_and_every_episode_end_is_reported_once():
    task = TaskConfig()
    game = KeepawayGame(task, seed=2)
    spy = Spy(game, task)
    run = drive(game, spy.decide, spy.end_episode, max_cycles=600)
    assert run.total_cycles == 600
    assert len(spy.ends) == len(run.durations) >= 2
    assert [e for _, e in spy.ends] == run.durations
    assert [ep for ep, _ in spy.ends] == list(range(len(spy.ends)))  # reset between episodes
    assert np.all(np.diff(run.end_cycles) == np.array(run.durations[1:]))
    np.testing.assert_allclose(run.hold_time_s, 0.1 * np.array(run.durations))
    assert len(set(spy.decisions)) == len(spy.decisions)  # one decision per keeper and cycle
    # the same game played by hand, cycle by cycle, decides the same keepers at the same cycles
    again, hand = KeepawayGame(task, seed=2), []
    policy = make_policy("hand_coded", task, 0)
    for _ in range(600):
        due = again.deciding_keepers()
        hand += [(again.episode, again.cycle, k) for k in due]
        if again.step({k: int(policy(again.state(k))) for k in due}).done:
            again.reset()
    assert hand == spy.decisions


def test_after_episode_stops_before_the_next_episode_and_max_cycles_mid_episode():
    task = TaskConfig()
    game = KeepawayGame(task, seed=4)
    spy = Spy(game, task)
    run = drive(game, spy.decide, spy.end_episode, 10**6, lambda r: len(r.durations) == 3)
    assert len(run.durations) == 3 and run.total_cycles == run.end_cycles[-1]
    assert game.cycle == run.durations[-1]  # not reset: the caller sees the ended episode
    short = drive(KeepawayGame(task, seed=4), lambda k, s, r: 0, lambda g, c: None, 5)
    assert short.total_cycles == 5 and short.durations == []


def test_play_cycle_steps_once_with_the_due_keepers_actions():
    task = TaskConfig()
    game = KeepawayGame(task, seed=1)
    for cycle in range(1, 200):
        due, asked = list(game.deciding_keepers()), []
        res = play_cycle(game, lambda k, s, r: asked.append(k) or 0)
        assert asked == due and res.defaulted == () and game.total_cycles == cycle
        if res.done:
            break
    assert res.done  # HoldBall for ever: the takers win the ball within 200 cycles


def test_keeper_team_shared_representation_hears_one_episode_end():
    class Keeper:
        def __init__(self):
            self.calls = []

        def decide(self, state, reward):
            return 0

        def end_episode(self, reward, cycles, notify):
            self.calls.append((reward, cycles, notify))

    game = KeepawayGame(TaskConfig(), seed=0)
    for shared, notified in ((True, [True, False, False]), (False, [True, True, True])):
        keepers = [Keeper() for _ in range(3)]
        KeeperTeam(keepers, shared).end_episode(game, 7)
        assert [kp.calls[0][2] for kp in keepers] == notified
        assert [kp.calls[0][:2] for kp in keepers] == [
            (game.reward_since_decision(k), 7) for k in range(3)]
