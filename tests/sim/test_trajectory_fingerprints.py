"""Trajectory fingerprints: speed work on the kernels must leave every game bit-identical.

Each case plays a few thousand cycles (fixed seed, task, physics preset, perception mode, driver)
and hashes, every cycle, the true world (positions, velocities, body angles, integer state) and
every player's world model; FINGERPRINTS holds the sha256 recorded from the code at the commit
that last changed them. A deliberate behaviour change regenerates them (say so in its commit):

    .venv/bin/python tests/sim/test_trajectory_fingerprints.py > /tmp/fp.txt

prints the new FINGERPRINTS dict to paste below.
"""

from __future__ import annotations

import hashlib
import sys

import numpy as np
import pytest

from keepaway_sim import BatchedGames, KeepawayGame, KeepawayParams, TaskConfig, make_policy
from keepaway_sim.params import simple_skills

# (name, n_keepers, n_takers, physics, perception, seed, driver, cycles, switches)
# drivers: "api" = KeepawayGame + hand-coded policy through state(k) (the trainer's loop);
# "run" = BatchedGames.run of a kernel policy, 3 games, serial; "step" = BatchedGames.step with
# seeded random outside actions (a learner's use), 3 games.
CASES = [
    (f"api-{t}-{ph}-{pe}", int(t[0]), int(t[2]), ph, pe, 11, "api", 1500, "")
    for t in ("3v2", "4v3") for ph in ("v9", "server19") for pe in ("full", "server")
] + [
    ("run-3v2-v9-full-hand", 3, 2, "v9", "full", 5, "run:hand_coded", 600, ""),
    ("run-3v2-server19-server-random", 3, 2, "server19", "server", 6, "run:random", 600, ""),
    ("run-5v4-v9-server-hand", 5, 4, "v9", "server", 7, "run:hand_coded", 300, ""),
    ("run-5v4-server19-full-hold", 5, 4, "server19", "full", 8, "run:always_hold", 300, ""),
    ("step-4v3-server19-server", 4, 3, "server19", "server", 9, "step", 600, ""),
    ("api-3v2-v9-exact", 3, 2, "v9", "exact", 12, "api", 1000, ""),
    ("api-3v2-v9-full-simple", 3, 2, "v9", "full", 13, "api", 1000, "simple"),
    ("api-4v3-server19-server-ut-switches", 4, 3, "server19", "server", 14, "api", 1000,
     "no_close_no_rush"),
    ("api-3v2-server19-server-localisation", 3, 2, "server19", "server", 11, "api", 1500,
     "localisation"),
    ("api-3v2-server19-server-int-commands", 3, 2, "server19", "server", 11, "api", 1500,
     "int_commands"),
]


def _behaviour(perception: str, switches: str) -> KeepawayParams:
    b = KeepawayParams(perception=perception)
    if switches == "simple":
        return simple_skills(b)
    if switches == "localisation":
        import dataclasses

        return dataclasses.replace(b, wm_localisation=True)
    if switches == "int_commands":
        import dataclasses

        return dataclasses.replace(b, ut_int_commands=True, taker_rush_held_ball=False)
    if switches == "no_close_no_rush":
        import dataclasses

        return dataclasses.replace(b, ut_intercept_close=False, taker_rush_held_ball=False)
    return b


def fingerprint(case) -> str:
    """sha256 over every cycle's world and world models (and episode ends) of one case."""
    _, n, m, physics, perception, seed, driver, cycles, switches = case
    task = TaskConfig(n, m, 20.0, physics)
    beh = _behaviour(perception, switches)
    h = hashlib.sha256()
    if driver == "api":
        game = KeepawayGame(task, seed=seed, behaviour=beh)
        pol = make_policy("hand_coded", task)
        for _ in range(cycles):
            r = game.step({k: pol(game.state(k)) for k in game.deciding_keepers()})
            for a in (game._pos, game._vel, game._body, game._ist, *game._wm):
                h.update(a.tobytes())
            if r.done:
                h.update(f"end {r.cycle} {r.end_reason}".encode())
                game.reset()
        return h.hexdigest()
    games = BatchedGames(task, 3, seed=seed, behaviour=beh, parallel=False)
    if driver.startswith("run:"):
        for _ in range(cycles // 50):
            rec = games.run(driver[4:], 50)
            for a in (games._pos, games._vel, games._body, games._ist, *games._wm, rec.game,
                      rec.cycles, rec.end_reason):
                h.update(np.ascontiguousarray(a).tobytes())
        return h.hexdigest()
    rng = np.random.default_rng(seed)
    for _ in range(cycles):
        acts = rng.integers(-1, n, size=(3, n))
        s = games.step(acts)
        for a in (games._pos, games._vel, games._body, games._ist, *games._wm, s.done,
                  s.end_reason, s.final_reward, games.states()):
            h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


# Recorded at 78cf1e7 (the "full" and "exact" cases unchanged from ae51e09); the localisation
# case from fid at 3ea6662 (KeepawayParams.wm_localisation on, the only case that turns it on:
# it is off by default, and with it off every other case gives these fingerprints); the
# int-commands case from takerfreeze (KeepawayParams.ut_int_commands and the UT takers at a
# held ball, both off by default).
FINGERPRINTS = {
    'api-3v2-v9-full': '5a43724bf31353ea8a5140f8be57e793d2a32c934ca34ebba9fc38bb1d606879',
    'api-3v2-v9-server': 'e5adfae3daeb5cd708340dbe7622f8353d7b0cc23666d78c0f48b45fa43d8f9a',
    'api-3v2-server19-full': '4bd823ee6ef6e206c5a32868e4eda30e98427c64898c986491fcbdcdaada244e',
    'api-3v2-server19-server': '1eebab1069c7bdc2668d64c75538a6d084d69375ac6ba6c7a935ff68b1cf5b29',
    'api-4v3-v9-full': '9a92a592d649038482f6ab26b81309aec494b9092fc2ddd3995ed8660543d735',
    'api-4v3-v9-server': 'c632877d6e26c8d6e84506481ac33c7baa24727ef75ec4d5add88994d95332e7',
    'api-4v3-server19-full': '0d7b586b8f0484120a957529a44aee98491b4a0b400149ac4fe0938a5ecd96ba',
    'api-4v3-server19-server': '7b74de04bd10cf8b616a328309a6d2768a5da6f5af57100d2cac5e987cfa8905',
    'run-3v2-v9-full-hand': 'a1b6b2e674f8e688aa7ae556096855ef3156a00856fb77cc05b23c495b18aa29',
    'run-3v2-server19-server-random':
        'ccf3309f750fc241684e14964c0b1e61fd05c238dacd9eb2fc0a873842bd1193',
    'run-5v4-v9-server-hand': '33124f741469574568c118919fdf48e0ac1777b32060a0fea495d7c704695615',
    'run-5v4-server19-full-hold':
        '5e283a4c1166d4bdb78eae9c14a00b5ab58a04c379e4bbfd9f0eee0b6f67c8ae',
    'step-4v3-server19-server': 'e7f3a54441c63d1aa26df0f93429cf82a8318da061be5f89eadf72aa45e58b39',
    'api-3v2-v9-exact': '54457586c5611be1140a4d5b3a592e369a8648e779094629a8f27d5f7128a7e7',
    'api-3v2-v9-full-simple': '1ecba57b49049d915daaecf5792a27c4a03d305088f525c59fc0cfa34c7f9757',
    'api-4v3-server19-server-ut-switches':
        '7838d81e580bddb71833baef27c0f9e222f4039703fb91f1f3fecfd5e8256e15',
    'api-3v2-server19-server-localisation':
        '316d010e25efd80c514f3f4231a4dcdbfc8d55c544cc3dfa99413fc6a359ecef',
    'api-3v2-server19-server-int-commands':
        'a160b293fac1d5e8287ea3e6552833f229b134422ae4bb43ec66f4cf45dca4b2',
}


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_trajectory_fingerprint_unchanged(case):
    assert fingerprint(case) == FINGERPRINTS[case[0]], (
        f"{case[0]}: the trajectory changed; if deliberate, regenerate FINGERPRINTS (module "
        f"docstring) and say so in the commit message")


if __name__ == "__main__":
    print("FINGERPRINTS = {")
    for c in CASES:
        line = f"    {c[0]!r}: {fingerprint(c)!r},"
        print(line if len(line) <= 99 else line.replace(": ", ":\n        ", 1), flush=True)
    print("}")
    sys.exit(0)
