"""rclpy nodes of the transfer tools: `recorder_node` (topics to MCAP), `replay_node` (back)."""
