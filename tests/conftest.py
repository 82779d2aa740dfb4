"""Session-wide test isolation: each test run owns a ROS domain, discovery stays on this machine.
KEEPAWAY_TEST_LOAD=N: N CPU-bound processes compete with the tests for the whole session (started
once per run: by the pytest-xdist controller, not again in every worker)."""
import load
import ros_domain

ros_domain.claim_for_this_run()
_load = None


def pytest_sessionstart(session):
    global _load
    if not hasattr(session.config, "workerinput"):  # an xdist worker has workerinput
        _load = load.from_env()


def pytest_sessionfinish(session, exitstatus):
    if _load is not None:
        _load.close()


# Files that take longest go first, so that with pytest-xdist (scripts/test.sh runs the files on
# several workers, each file on one, in this order: --no-loadscope-reorder) the run does not end
# waiting for one of them. Summed `--durations=0` per file (docs/benchmarks.md, "Test suite");
# order within a file is unchanged.
LONGEST_FIRST = (
    "tests/conformance/test_params.py", "tests/setup/test_ros2_run.py",
    "tests/experiments/test_experiment_runs.py", "tests/nodes/test_faults.py",
    "tests/replay/test_replay_ros.py", "tests/multihost/test_ray_across_hosts.py",
    "tests/experiments/test_transfer_starts_higher.py", "tests/conformance/test_launch.py",
    "tests/conformance/test_introspection.py", "tests/nodes/test_bringup.py",
    "tests/nodes/test_recorder.py", "tests/conformance/test_services.py",
    "tests/replay/test_recorded_episodes.py", "tests/multihost/test_ros_across_hosts.py",
    "tests/agents/test_learning.py", "tests/nodes/test_kill_rejoin.py",
    "tests/nodes/test_learning_over_ros.py", "tests/nodes/test_entry_points.py",
    "tests/conformance/", "tests/nodes/", "tests/sim/test_perception.py", "tests/params/",
    "tests/reliability/test_cli_sweep.py",
)


def _rank(path: str) -> int:
    return next((i for i, p in enumerate(LONGEST_FIRST) if path.startswith(p)),
                len(LONGEST_FIRST))


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=lambda item: _rank(item.nodeid))  # stable: the rest keeps its order
