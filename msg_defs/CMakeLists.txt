cmake_minimum_required(VERSION 3.8)
project(keepaway_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AgentState.msg"
  "msg/Decision.msg"
  "msg/Experience.msg"
  "msg/EpisodeSummary.msg"
  "srv/SwapRepresentation.srv"
  "srv/SaveCheckpoint.srv"
  DEPENDENCIES builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
