"""Session-wide test isolation: each test run owns a ROS domain, discovery stays on this machine.
KEEPAWAY_TEST_LOAD=N: N CPU-bound processes compete with the tests for the whole session."""
import load
import ros_domain

ros_domain.claim_for_this_run()
_load = None


def pytest_sessionstart(session):
    global _load
    _load = load.from_env()


def pytest_sessionfinish(session, exitstatus):
    if _load is not None:
        _load.close()
