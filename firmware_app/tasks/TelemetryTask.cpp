#include "firmware_app/tasks/TelemetryTask.hpp"

#include <cmath>

namespace explorb::app {
namespace {

void stampHeader(std_msgs_msg_dds__Header_& h, rt::Nanos t, const char* frame) noexcept {
  h.stamp.sec = static_cast<std::int32_t>(t / rt::kNanosPerSecond);
  h.stamp.nanosec = static_cast<std::uint32_t>(t % rt::kNanosPerSecond);
  h.frame_id = const_cast<char*>(frame);
}

std::uint8_t driveState(const can::WheelState& w, bool active) noexcept {
  if (!active) return 0;                                           // DRIVE_UNKNOWN
  if (!w.alive) return 4;                                          // DRIVE_LOST
  if (w.faulted) return 3;                                         // DRIVE_FAULT
  return w.state == can::cia402::State::OperationEnabled ? 2 : 1;  // ENABLED : DISABLED
}

}  // namespace

TelemetryTask::TelemetryTask(TelemetryWriters writers, const rt::Scheduler& scheduler, NavigationTask& navigation,
                             HealthTask& health, const TrackingTask& tracking, const sensors::CameraInput* camera,
                             const sensors::ScanInput* scans)
    : w_(std::move(writers)),
      scheduler_(scheduler),
      navigation_(navigation),
      health_(health),
      tracking_(tracking),
      camera_(camera),
      scans_(scans),
      tasks_(scheduler.taskCount()),
      drives_(2),
      sensors_(2) {}

void TelemetryTask::count(const dds::Status& s) noexcept {
  (s.ok() ? published_ : failed_).fetch_add(1, std::memory_order_relaxed);
}

void TelemetryTask::run(const rt::TaskContext&) noexcept {
  (void)navigation_.status(mission_);
  (void)health_.report(report_);
  const rt::Nanos stamp = report_.stamp;  // the mission clock
  publishState(stamp);
  if (runs_++ % 5 == 0) {
    publishTiming(stamp);
    publishHealth(stamp);
  }
}

void TelemetryTask::publishState(rt::Nanos stamp) {
  if (!w_.state) return;
  const SlamCounters& c = tracking_.counters();
  dds::State m{};
  stampHeader(m.header, stamp, "map");
  m.mission_state = static_cast<std::uint8_t>(mission_.state);
  m.tracking_state = static_cast<std::uint8_t>(c.state.load(std::memory_order_relaxed));
  m.pose.position = {mission_.base.x, mission_.base.y, 0};
  m.pose.orientation = {0, 0, std::sin(mission_.base.yaw / 2), std::cos(mission_.base.yaw / 2)};
  m.velocity.linear.x = mission_.v;
  m.velocity.angular.z = mission_.w;
  m.distance_travelled = report_.distance;
  m.keyframes = static_cast<std::uint32_t>(c.keyframes.load(std::memory_order_relaxed));
  m.map_points = static_cast<std::uint32_t>(c.mapPoints.load(std::memory_order_relaxed));
  m.loop_closures = static_cast<std::uint32_t>(c.loopsClosed.load(std::memory_order_relaxed));
  m.frontiers = 0;  // no exploration yet: the route follower
  m.frames_dropped = camera_ != nullptr ? camera_->counters().overwritten : 0;
  count(w_.state->write(m));
}

void TelemetryTask::publishTiming(rt::Nanos stamp) {
  if (!w_.timing) return;
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const rt::TaskSpec& t = scheduler_.task(i);
    const rt::TaskStatsSnapshot s = scheduler_.stats(i).snapshot();
    tasks_[i] = {const_cast<char*>(t.name.data()),
                 s.runs,
                 t.budget,
                 s.lastExec,
                 s.meanExec,
                 s.p50Exec,
                 s.p99Exec,
                 s.maxExec,
                 s.budgetOverruns,
                 s.deadlineMisses,
                 s.skippedReleases,
                 s.p99AbsJitter};
  }
  dds::Timing m{};
  stampHeader(m.header, stamp, "");
  dds::borrow(m.tasks, tasks_.data(), static_cast<std::uint32_t>(tasks_.size()));
  count(w_.timing->write(m));
}

void TelemetryTask::publishHealth(rt::Nanos stamp) {
  if (!w_.health) return;
  const can::WheelState* wheels[] = {&report_.motor.left, &report_.motor.right};
  for (std::size_t i = 0; i < 2; ++i) {
    drives_[i] = {static_cast<std::uint8_t>(i + 1), driveState(*wheels[i], report_.motorActive), wheels[i]->alive,
                  wheels[i]->emergencies, wheels[i]->lastErrorCode};
  }
  const sensors::CameraInputCounters cam = camera_ != nullptr ? camera_->counters() : sensors::CameraInputCounters{};
  sensors_[0] = {const_cast<char*>("rt/camera/color/image_raw"), 0.0, cam.published, cam.rejected, cam.overwritten};
  sensors_[1] = {const_cast<char*>("rt/scan"), report_.scanAge, scans_ != nullptr ? scans_->received() : 0,
                 scans_ != nullptr ? scans_->rejected() : 0, scans_ != nullptr ? scans_->dropped() : 0};
  dds::Health m{};
  stampHeader(m.header, stamp, "");
  dds::borrow(m.drives, drives_.data(), 2);
  dds::borrow(m.sensors, sensors_.data(), 2);
  m.faults = report_.faults;
  m.can_error_frames = report_.motor.bus.errorFrames;
  count(w_.health->write(m));
}

}  // namespace explorb::app
