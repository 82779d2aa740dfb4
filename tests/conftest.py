"""Session-wide test isolation: each test run owns a ROS domain, discovery stays on this machine."""
import fcntl
import os
import tempfile

DOMAINS = range(1, 101)  # valid ROS_DOMAIN_IDs on Linux are 0..101; 0 is everyone's default


def claim_domain(first: int | None = None) -> tuple[int, object]:
    """Lock a free domain id for this process, trying `first` first (released at process end)."""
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


if "ROS_DOMAIN_ID" not in os.environ:
    _DOMAIN, _LOCK = claim_domain()  # children inherit the id; the lock lives as long as pytest
    os.environ["ROS_DOMAIN_ID"] = str(_DOMAIN)
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
