#pragma once
// The simulator's sensor data as the ROS 2 messages the robot reads (SPEC section 4): rgb8 and
// 16UC1 (mm) images, camera_info, a REP 117 LaserScan, the clock and the ground-truth pose. The
// messages borrow the caller's buffers (zero copy); Writer::write serialises before it returns.
#include <opencv2/core.hpp>

#include <array>
#include <vector>

#include "drivers/dds/Types.hpp"
#include "realtime/time/Time.hpp"
#include "sim_bridge/simulator/render/Sensors.hpp"

namespace explorb::sim {

inline constexpr const char* kCameraFrame = "camera_link";
inline constexpr const char* kLaserFrame = "laser";
inline constexpr const char* kMapFrame = "map";

[[nodiscard]] dds::Time toTime(rt::Nanos t) noexcept;
// rgb8 from a CV_8UC3 RGB image, 16UC1 from a CV_16UC1 one (both continuous).
[[nodiscard]] dds::Image imageMessage(const cv::Mat& image, rt::Nanos stamp);
// Pinhole, no distortion (plumb_bob with zeros in `d`, which must outlive the message).
[[nodiscard]] dds::CameraInfo cameraInfoMessage(const CameraModel& cam, rt::Nanos stamp, std::array<double, 5>& d);
// Beams counter-clockwise from -pi, as castScan() returns them.
[[nodiscard]] dds::LaserScan scanMessage(const LidarModel& lidar, double scanHz, const std::vector<float>& ranges,
                                         rt::Nanos stamp);
[[nodiscard]] dds::Clock clockMessage(rt::Nanos t) noexcept;
// base_link in the map frame (z = 0, yaw about z).
[[nodiscard]] dds::PoseStamped groundTruthMessage(const BasePose& pose, rt::Nanos stamp) noexcept;

}  // namespace explorb::sim
