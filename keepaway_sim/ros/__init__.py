"""rclpy nodes of the simulator: `simulator_node` (the game over ROS 2), `bringup`, `demo`."""
