#pragma once
// THE topic table (SPEC section 4; PX4 declares its bridged topics in one table): every topic the
// system speaks, its type name on the wire, direction, QoS profile and nominal rate.
#include <string_view>

#include "drivers/dds/Qos.hpp"

namespace explorb::dds {

struct TopicSpec {
  std::string_view name;
  std::string_view type;  // DDS type name (ROS 2 mangling)
  std::string_view direction;
  QosProfile qos;
  double rateHz;  // 0 = on demand
};

inline constexpr TopicSpec kTopics[] = {
    {"rt/camera/color/image_raw", "sensor_msgs::msg::dds_::Image_", "sim -> robot", QosProfile::Sensor, 30},
    {"rt/camera/depth/image_raw", "sensor_msgs::msg::dds_::Image_", "sim -> robot", QosProfile::Sensor, 30},
    {"rt/camera/camera_info", "sensor_msgs::msg::dds_::CameraInfo_", "sim -> robot", QosProfile::Latched, 1},
    {"rt/scan", "sensor_msgs::msg::dds_::LaserScan_", "sim -> robot", QosProfile::Sensor, 10},
    {"rt/clock", "rosgraph_msgs::msg::dds_::Clock_", "sim -> all", QosProfile::Sensor, 100},
    {"rt/sim/ground_truth", "geometry_msgs::msg::dds_::PoseStamped_", "sim -> evaluation", QosProfile::Reliable, 30},
    {"rt/cmd_vel", "geometry_msgs::msg::dds_::Twist_", "robot -> sim", QosProfile::Sensor, 10},
    {"rt/explorb/state", "explorb_msgs::msg::dds_::State_", "robot -> ground", QosProfile::Reliable, 5},
    {"rt/map", "nav_msgs::msg::dds_::OccupancyGrid_", "robot -> ground", QosProfile::Latched, 1},
    {"rt/explorb/pose_graph", "explorb_msgs::msg::dds_::PoseGraph_", "robot -> ground", QosProfile::Latched, 1},
    {"rt/explorb/frontiers", "explorb_msgs::msg::dds_::Frontiers_", "robot -> ground", QosProfile::Reliable, 0},
    {"rt/explorb/timing", "explorb_msgs::msg::dds_::Timing_", "robot -> ground", QosProfile::Reliable, 1},
    {"rt/explorb/health", "explorb_msgs::msg::dds_::Health_", "robot -> ground", QosProfile::Reliable, 1},
    {"rt/explorb/command", "explorb_msgs::msg::dds_::Command_", "ground -> robot", QosProfile::Reliable, 0},
};

// The table's entry for a topic name, nullptr if the table has none.
constexpr const TopicSpec* findTopic(std::string_view name) noexcept {
  for (const TopicSpec& t : kTopics) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

// The table's QoS profile for a topic; the reliable profile for names the table does not have.
constexpr QosProfile qosOf(std::string_view name) noexcept {
  const TopicSpec* t = findTopic(name);
  return t != nullptr ? t->qos : QosProfile::Reliable;
}

}  // namespace explorb::dds
