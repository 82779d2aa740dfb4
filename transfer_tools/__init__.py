"""Transfer tools: Complexification, Offline RT (2a-2d), experience I/O and MCAP bags (no ROS)."""
