"""keepaway_sim: RoboCup Keepaway simulator (soccer-server v9 physics, referee, skills, SMDP API).

Pure numpy + numba, no ROS. Public API: TaskConfig, ServerParams, KeepawayParams, KeepawayGame,
StepResult, make_policy, BatchedGames, run_episodes, parallel_env (imported lazily).

Design: a functional core of ``@njit(cache=True)`` kernels over flat float64/int64 arrays (one
game's world, layout.py) -- physics.py, skills.py, behaviour.py, referee.py, state_vars.py, with
cycle.step_world the one function that advances a world. Noise is drawn in Python from the
game's seeded numpy Generator in blocks (noise.py) and passed in, so trajectories depend on the
seed only. KeepawayGame, the PettingZoo env and the policies are thin shells over the kernels;
batched.py loops the same step_world over B games inside one kernel call (optionally on numba
threads). Every kernel module is imported here, inside kernel_cache(), so numba caches them by
source hash (first-call compile is ~10-30 s once per source version; later imports load it).
"""

from keepaway_sim.kernel_cache import kernel_cache as _kernel_cache

with _kernel_cache():
    from keepaway_sim.params import KeepawayParams, ServerParams
    from keepaway_sim.task import TaskConfig
    from keepaway_sim.game import KeepawayGame, StepResult
    from keepaway_sim.policies import POLICIES, make_policy
    from keepaway_sim.batched import BatchedGames, run_episodes

__all__ = ["TaskConfig", "ServerParams", "KeepawayParams", "KeepawayGame", "StepResult",
           "make_policy", "POLICIES", "BatchedGames", "run_episodes", "parallel_env"]


def __getattr__(name):
    """Import the PettingZoo env lazily (pettingzoo/gymnasium are slow to import)."""
    if name == "parallel_env":
        from keepaway_sim.env import parallel_env

        return parallel_env
    raise AttributeError(f"module 'keepaway_sim' has no attribute {name!r}")
