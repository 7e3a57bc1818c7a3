#include "sim_bridge/simulator/app/SensorMessages.hpp"

#include <cmath>

#include "drivers/dds/Endpoint.hpp"

namespace explorb::sim {
namespace {

dds::Header header(rt::Nanos stamp, const char* frame) noexcept {
  dds::Header h{};
  h.stamp = toTime(stamp);
  h.frame_id = const_cast<char*>(frame);  // Cyclone's generated C types are not const-correct
  return h;
}

}  // namespace

dds::Time toTime(rt::Nanos t) noexcept {
  dds::Time out{};
  out.sec = static_cast<std::int32_t>(t / rt::kNanosPerSecond);
  out.nanosec = static_cast<std::uint32_t>(t % rt::kNanosPerSecond);
  return out;
}

dds::Image imageMessage(const cv::Mat& image, rt::Nanos stamp) {
  CV_Assert(image.isContinuous() && (image.type() == CV_8UC3 || image.type() == CV_16UC1));
  dds::Image m{};
  m.header = header(stamp, kCameraFrame);
  m.width = static_cast<std::uint32_t>(image.cols);
  m.height = static_cast<std::uint32_t>(image.rows);
  m.encoding = const_cast<char*>(image.type() == CV_8UC3 ? "rgb8" : "16UC1");
  m.is_bigendian = 0;
  m.step = static_cast<std::uint32_t>(image.step[0]);
  dds::borrow(m.data, image.data, static_cast<std::uint32_t>(image.total() * image.elemSize()));
  return m;
}

dds::CameraInfo cameraInfoMessage(const CameraModel& cam, rt::Nanos stamp, std::array<double, 5>& d) {
  dds::CameraInfo m{};
  m.header = header(stamp, kCameraFrame);
  m.width = static_cast<std::uint32_t>(cam.width);
  m.height = static_cast<std::uint32_t>(cam.height);
  m.distortion_model = const_cast<char*>("plumb_bob");
  d.fill(0.0);
  dds::borrow(m.d, d.data(), static_cast<std::uint32_t>(d.size()));
  const double k[9] = {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1};
  for (int i = 0; i < 9; ++i) m.k[i] = k[i];
  m.r[0] = m.r[4] = m.r[8] = 1;
  const double p[12] = {cam.fx, 0, cam.cx, 0, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0};
  for (int i = 0; i < 12; ++i) m.p[i] = p[i];
  return m;
}

dds::LaserScan scanMessage(const LidarModel& lidar, double scanHz, const std::vector<float>& ranges, rt::Nanos stamp) {
  dds::LaserScan m{};
  m.header = header(stamp, kLaserFrame);
  m.angle_min = static_cast<float>(-M_PI);
  m.angle_increment = static_cast<float>(2 * M_PI / lidar.beams);
  m.angle_max = m.angle_min + static_cast<float>(lidar.beams - 1) * m.angle_increment;
  m.scan_time = scanHz > 0 ? static_cast<float>(1.0 / scanHz) : 0.0F;
  m.time_increment = 0;  // every beam is cast at the stamp: no motion distortion to undo
  m.range_min = static_cast<float>(lidar.minRange);
  m.range_max = static_cast<float>(lidar.maxRange);
  dds::borrow(m.ranges, const_cast<float*>(ranges.data()), static_cast<std::uint32_t>(ranges.size()));
  return m;
}

dds::Clock clockMessage(rt::Nanos t) noexcept {
  dds::Clock m{};
  m.clock = toTime(t);
  return m;
}

dds::PoseStamped groundTruthMessage(const BasePose& pose, rt::Nanos stamp) noexcept {
  dds::PoseStamped m{};
  m.header = header(stamp, kMapFrame);
  m.pose.position.x = pose.x;
  m.pose.position.y = pose.y;
  m.pose.orientation.z = std::sin(pose.yaw / 2);
  m.pose.orientation.w = std::cos(pose.yaw / 2);
  return m;
}

}  // namespace explorb::sim
