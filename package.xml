<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>keepaway</name>
  <version>0.1.0</version>
  <description>A ROS 2 testbed for reinforcement learning in RoboCup-soccer Keepaway and for
    representation transfer (Taylor and Stone 2007): a Keepaway simulator, independently learning
    keeper nodes with swappable representations, MCAP experience logs and offline transfer tools.</description>
  <maintainer email="keepaway@example.org">keepaway maintainers</maintainer>
  <license>Apache-2.0</license>

  <depend>keepaway_msgs</depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
