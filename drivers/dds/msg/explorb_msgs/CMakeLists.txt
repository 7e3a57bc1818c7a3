# A ROS 2 package (not built by explorb-rt): colcon build --packages-select explorb_msgs
cmake_minimum_required(VERSION 3.8)
project(explorb_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/State.msg msg/PoseGraphVertex.msg msg/PoseGraphEdge.msg msg/PoseGraph.msg
  msg/FrontierCandidate.msg msg/Frontiers.msg msg/TaskTiming.msg msg/Timing.msg
  msg/DriveHealth.msg msg/SensorHealth.msg msg/Health.msg msg/Command.msg
  DEPENDENCIES std_msgs geometry_msgs)
ament_package()
