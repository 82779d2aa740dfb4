"""ROS domain ids for test runs: each pytest process locks one, so concurrent runs never share."""
import fcntl
import os
import tempfile

DOMAINS = range(1, 101)  # valid ROS_DOMAIN_IDs on Linux are 0..101; 0 is everyone's default
claimed: int | None = None  # the id this process locked, if it claimed one
_lock = None


def claim_domain(first: int | None = None) -> tuple[int, object]:
    """Lock a free domain id, trying `first` first; (id, lock file held until process end)."""
    start = DOMAINS.index(first) if first is not None else os.getpid() % len(DOMAINS)
    for k in range(len(DOMAINS)):
        domain = DOMAINS[(start + k) % len(DOMAINS)]
        lock = open(os.path.join(tempfile.gettempdir(), f"keepaway-ros-domain-{domain}.lock"), "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        return domain, lock
    raise RuntimeError(f"all ROS domains {DOMAINS.start}..{DOMAINS.stop - 1} are in use by tests")


MARK = "KEEPAWAY_TEST_CLAIMED_DOMAIN"  # the id a test process claimed, seen by its children


def claim_for_this_run() -> None:
    """Give this process (and its children) a locked domain unless ROS_DOMAIN_ID is set from
    outside. A pytest-xdist worker inherits its controller's claimed id: it claims its own."""
    global claimed, _lock
    inherited = os.environ.get(MARK)
    if "ROS_DOMAIN_ID" not in os.environ or (
            inherited == os.environ["ROS_DOMAIN_ID"] and "PYTEST_XDIST_WORKER" in os.environ):
        claimed, _lock = claim_domain()
        os.environ["ROS_DOMAIN_ID"] = os.environ[MARK] = str(claimed)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
