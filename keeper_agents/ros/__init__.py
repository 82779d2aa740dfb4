"""rclpy nodes of the learners: `keeper_node` (acting, swappable), `offline_keeper` (replayed)."""
