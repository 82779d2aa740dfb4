"""Session-wide test isolation: each test run owns a ROS domain, discovery stays on this machine."""
import ros_domain

ros_domain.claim_for_this_run()
