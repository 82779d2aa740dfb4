"""Session-wide test isolation: each test run gets its own ROS domain, discovery stays local."""
import os

# One domain per pytest process (0..101 are valid on Linux); children inherit it.
os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
