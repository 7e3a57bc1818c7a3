<?xml version="1.0"?>
<package format="3">
  <name>explorb_msgs</name>
  <version>0.1.0</version>
  <description>explorb-rt's telemetry and command messages, so that ROS 2 tools read every topic of the robot
    (copy this folder into a colcon workspace and build it; the DDS wire types match drivers/dds/idl/explorb_msgs.idl).</description>
  <maintainer email="explorb-rt@example.invalid">explorb-rt</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
