#pragma once
// ROS 2 message definitions as MCAP "ros2msg" schemas (the .msg text of the type, then each type
// it uses after a line of '=' and "MSG: pkg/Type"), so Foxglove and rosbag2 can decode the
// recorded CDR. Standard messages are written from the public ROS 2 definitions; explorb_msgs
// come from the shipped .msg files at build time.
#include <string>
#include <string_view>

namespace explorb::gs {

// The schema of a ROS 2 type ("sensor_msgs/msg/Image"); empty if unknown.
[[nodiscard]] std::string ros2MsgSchema(std::string_view rosType);

}  // namespace explorb::gs
