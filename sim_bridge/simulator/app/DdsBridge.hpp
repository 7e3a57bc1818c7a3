#pragma once
// The simulator's DDS side: a writer for every topic it publishes and the reader of rt/cmd_vel,
// with the QoS of the project's topic table (drivers/dds/Topics.hpp), all on one participant.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "sim_bridge/simulator/app/Simulation.hpp"

namespace explorb::sim {

struct VelocityCommand {
  double v{0}, w{0};  // m/s (linear.x), rad/s (angular.z)
};

struct BridgeCounters {
  std::uint64_t frames{0}, scans{0}, clocks{0}, commands{0}, rejectedCommands{0}, writeErrors{0};
};

class DdsBridge {
 public:
  static std::variant<std::unique_ptr<DdsBridge>, dds::Status> create(std::uint32_t domain);

  void publishClock(rt::Nanos now);
  void publishCameraInfo(const CameraModel& cam, rt::Nanos now);
  // Colour, depth and the ground-truth pose, all with the frame's stamp.
  void publishFrame(const RgbdImage& image, const BasePose& truth, rt::Nanos stamp);
  void publishScan(const LidarModel& lidar, double scanHz, const std::vector<float>& ranges, rt::Nanos stamp);

  // Waits up to `timeout` for rt/cmd_vel; the newest command taken, if any.
  std::optional<VelocityCommand> takeCommand(dds_duration_t timeout);
  [[nodiscard]] const BridgeCounters& counters() const noexcept { return counters_; }

 private:
  DdsBridge(dds::Participant p, dds::Writer<dds::Image> color, dds::Writer<dds::Image> depth,
            dds::Writer<dds::CameraInfo> info, dds::Writer<dds::LaserScan> scan, dds::Writer<dds::Clock> clock,
            dds::Writer<dds::PoseStamped> truth, dds::Reader<dds::Twist> cmdVel);
  template <typename T>
  void write(const dds::Writer<T>& w, const T& sample);

  dds::Participant participant_;
  dds::Writer<dds::Image> color_, depth_;
  dds::Writer<dds::CameraInfo> info_;
  dds::Writer<dds::LaserScan> scan_;
  dds::Writer<dds::Clock> clock_;
  dds::Writer<dds::PoseStamped> truth_;
  dds::Reader<dds::Twist> cmdVel_;
  std::array<double, 5> distortion_{};
  BridgeCounters counters_;
};

}  // namespace explorb::sim
