#include "sim_bridge/simulator/app/DdsBridge.hpp"

#include <utility>

#include "drivers/dds/Topics.hpp"
#include "sim_bridge/simulator/app/SensorMessages.hpp"

namespace explorb::sim {
namespace {

template <typename T, template <typename> class Endpoint>
std::variant<Endpoint<T>, dds::Status> endpoint(const dds::Participant& p, std::string_view topic) {
  return Endpoint<T>::create(p, topic, dds::qosOf(topic));
}

}  // namespace

std::variant<std::unique_ptr<DdsBridge>, dds::Status> DdsBridge::create(std::uint32_t domain) {
  auto p = dds::Participant::create(dds::DomainConfig{domain, {}});
  if (auto* s = std::get_if<dds::Status>(&p)) return *s;
  const dds::Participant& part = std::get<dds::Participant>(p);
  auto color = endpoint<dds::Image, dds::Writer>(part, "rt/camera/color/image_raw");
  auto depth = endpoint<dds::Image, dds::Writer>(part, "rt/camera/depth/image_raw");
  auto info = endpoint<dds::CameraInfo, dds::Writer>(part, "rt/camera/camera_info");
  auto scan = endpoint<dds::LaserScan, dds::Writer>(part, "rt/scan");
  auto clock = endpoint<dds::Clock, dds::Writer>(part, "rt/clock");
  auto truth = endpoint<dds::PoseStamped, dds::Writer>(part, "rt/sim/ground_truth");
  auto cmd = endpoint<dds::Twist, dds::Reader>(part, "rt/cmd_vel");
  for (const dds::Status* s :
       {std::get_if<dds::Status>(&color), std::get_if<dds::Status>(&depth), std::get_if<dds::Status>(&info),
        std::get_if<dds::Status>(&scan), std::get_if<dds::Status>(&clock), std::get_if<dds::Status>(&truth),
        std::get_if<dds::Status>(&cmd)}) {
    if (s != nullptr) return *s;
  }
  return std::unique_ptr<DdsBridge>(
      new DdsBridge(std::move(std::get<dds::Participant>(p)), std::move(std::get<0>(color)),
                    std::move(std::get<0>(depth)), std::move(std::get<0>(info)), std::move(std::get<0>(scan)),
                    std::move(std::get<0>(clock)), std::move(std::get<0>(truth)), std::move(std::get<0>(cmd))));
}

DdsBridge::DdsBridge(dds::Participant p, dds::Writer<dds::Image> color, dds::Writer<dds::Image> depth,
                     dds::Writer<dds::CameraInfo> info, dds::Writer<dds::LaserScan> scan, dds::Writer<dds::Clock> clock,
                     dds::Writer<dds::PoseStamped> truth, dds::Reader<dds::Twist> cmdVel)
    : participant_(std::move(p)),
      color_(std::move(color)),
      depth_(std::move(depth)),
      info_(std::move(info)),
      scan_(std::move(scan)),
      clock_(std::move(clock)),
      truth_(std::move(truth)),
      cmdVel_(std::move(cmdVel)) {}

template <typename T>
void DdsBridge::write(const dds::Writer<T>& w, const T& sample) {
  if (!w.write(sample).ok()) ++counters_.writeErrors;
}

void DdsBridge::publishClock(rt::Nanos now) {
  write(clock_, clockMessage(now));
  ++counters_.clocks;
}

void DdsBridge::publishCameraInfo(const CameraModel& cam, rt::Nanos now) {
  write(info_, cameraInfoMessage(cam, now, distortion_));
}

void DdsBridge::publishFrame(const RgbdImage& image, const BasePose& truth, rt::Nanos stamp) {
  write(color_, imageMessage(image.color, stamp));
  write(depth_, imageMessage(image.depth, stamp));
  write(truth_, groundTruthMessage(truth, stamp));
  ++counters_.frames;
}

void DdsBridge::publishScan(const LidarModel& lidar, double scanHz, const std::vector<float>& ranges, rt::Nanos stamp) {
  write(scan_, scanMessage(lidar, scanHz, ranges, stamp));
  ++counters_.scans;
}

std::optional<VelocityCommand> DdsBridge::takeCommand(dds_duration_t timeout) {
  if (timeout > 0 && !cmdVel_.waitForData(timeout)) return std::nullopt;
  std::optional<VelocityCommand> newest;
  const std::uint64_t rejectedBefore = cmdVel_.counters().rejected;
  (void)cmdVel_.take([&](const dds::Twist& t, const dds_sample_info_t&) {
    newest = VelocityCommand{t.linear.x, t.angular.z};
    ++counters_.commands;
  });
  counters_.rejectedCommands += cmdVel_.counters().rejected - rejectedBefore;
  return newest;
}

}  // namespace explorb::sim
