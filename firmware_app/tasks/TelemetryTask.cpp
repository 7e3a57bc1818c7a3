#include "firmware_app/tasks/TelemetryTask.hpp"

namespace explorb::app {
namespace {

std::uint8_t driveState(const can::WheelState& w, bool active) noexcept {
  if (!active) return 0;                                           // DRIVE_UNKNOWN
  if (!w.alive) return 4;                                          // DRIVE_LOST
  if (w.faulted) return 3;                                         // DRIVE_FAULT
  return w.state == can::cia402::State::OperationEnabled ? 2 : 1;  // ENABLED : DISABLED
}

}  // namespace

TelemetryTask::TelemetryTask(const dds::Participant* participant, const rt::Scheduler& scheduler,
                             NavigationTask& navigation, HealthTask& health, const TrackingTask& tracking,
                             const sensors::CameraInput* camera, const sensors::ScanInput* scans)
    : out_(participant, scheduler.taskCount()),
      scheduler_(scheduler),
      navigation_(navigation),
      health_(health),
      tracking_(tracking),
      camera_(camera),
      scans_(scans) {}

void TelemetryTask::run(const rt::TaskContext&) noexcept {
  (void)navigation_.status(mission_);
  (void)health_.report(report_);
  out_.writeState(state());
  if (runs_++ % 5 == 0) {
    out_.writeTiming(report_.stamp, scheduler_);
    out_.writeHealth(health());
  }
}

telemetry::StateSample TelemetryTask::state() const noexcept {
  const SlamCounters& c = tracking_.counters();
  telemetry::StateSample s;
  s.stamp = report_.stamp;  // the mission clock
  s.missionState = static_cast<std::uint8_t>(mission_.state);
  s.trackingState = static_cast<std::uint8_t>(c.state.load(std::memory_order_relaxed));
  s.x = mission_.base.x;
  s.y = mission_.base.y;
  s.yaw = mission_.base.yaw;
  s.v = mission_.v;
  s.w = mission_.w;
  s.distance = report_.distance;
  s.keyframes = static_cast<std::uint32_t>(c.keyframes.load(std::memory_order_relaxed));
  s.mapPoints = static_cast<std::uint32_t>(c.mapPoints.load(std::memory_order_relaxed));
  s.loopClosures = static_cast<std::uint32_t>(c.loopsClosed.load(std::memory_order_relaxed));
  s.frontiers = 0;  // no exploration yet: the route follower
  s.framesDropped = camera_ != nullptr ? camera_->counters().overwritten : 0;
  return s;
}

telemetry::HealthSample TelemetryTask::health() const noexcept {
  telemetry::HealthSample h;
  h.stamp = report_.stamp;
  const can::WheelState* wheels[] = {&report_.motor.left, &report_.motor.right};
  for (std::size_t i = 0; i < 2; ++i) {
    h.drives[i] = {static_cast<std::uint8_t>(i + 1), driveState(*wheels[i], report_.motorActive), wheels[i]->alive,
                   static_cast<std::uint32_t>(wheels[i]->emergencies),
                   static_cast<std::uint16_t>(wheels[i]->lastErrorCode)};
  }
  const sensors::CameraInputCounters cam = camera_ != nullptr ? camera_->counters() : sensors::CameraInputCounters{};
  h.sensors[0] = {"rt/camera/color/image_raw", 0.0, cam.published, cam.rejected, cam.overwritten};
  h.sensors[1] = {"rt/scan", report_.scanAge, scans_ != nullptr ? scans_->received() : 0,
                  scans_ != nullptr ? scans_->rejected() : 0, scans_ != nullptr ? scans_->dropped() : 0};
  h.faults = report_.faults;
  h.canErrorFrames = report_.motor.bus.errorFrames;
  return h;
}

}  // namespace explorb::app
