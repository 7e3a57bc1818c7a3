#include "firmware_app/telemetry/RobotTelemetry.hpp"

#include <cmath>

namespace explorb::telemetry {

RobotTelemetry::RobotTelemetry(const dds::Participant* participant, std::size_t tasks)
    : tasks_(tasks), drives_(2), sensors_(2) {
  if (participant == nullptr) return;
  state_ = makeWriter<dds::State>(*participant, "rt/explorb/state");
  timing_ = makeWriter<dds::Timing>(*participant, "rt/explorb/timing");
  health_ = makeWriter<dds::Health>(*participant, "rt/explorb/health");
}

void RobotTelemetry::count(const dds::Status& s) noexcept {
  (s.ok() ? counters_.published : counters_.failed).fetch_add(1, std::memory_order_relaxed);
}

void RobotTelemetry::writeState(const StateSample& s) noexcept {
  if (!state_) return;
  dds::State m{};
  stampHeader(m.header, s.stamp, "map");
  m.mission_state = s.missionState;
  m.tracking_state = s.trackingState;
  m.pose.position = {s.x, s.y, 0};
  m.pose.orientation = {0, 0, std::sin(s.yaw / 2), std::cos(s.yaw / 2)};
  m.velocity.linear.x = s.v;
  m.velocity.angular.z = s.w;
  m.distance_travelled = s.distance;
  m.keyframes = s.keyframes;
  m.map_points = s.mapPoints;
  m.loop_closures = s.loopClosures;
  m.frontiers = s.frontiers;
  m.frames_dropped = s.framesDropped;
  count(state_->write(m));
}

void RobotTelemetry::writeTiming(rt::Nanos stamp, const rt::Scheduler& scheduler) noexcept {
  if (!timing_) return;
  for (std::size_t i = 0; i < tasks_.size(); ++i) {
    const rt::TaskSpec& t = scheduler.task(i);
    const rt::TaskStatsSnapshot s = scheduler.stats(i).snapshot();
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
  count(timing_->write(m));
}

void RobotTelemetry::writeHealth(const HealthSample& s) noexcept {
  if (!health_) return;
  for (std::size_t i = 0; i < 2; ++i) {
    const DriveSample& d = s.drives[i];
    drives_[i] = {d.node, d.state, d.alive, d.emergencies, d.lastErrorCode};
    const SensorSample& x = s.sensors[i];
    sensors_[i] = {const_cast<char*>(x.topic), x.age, x.received, x.rejected, x.dropped};
  }
  dds::Health m{};
  stampHeader(m.header, s.stamp, "");
  dds::borrow(m.drives, drives_.data(), 2);
  dds::borrow(m.sensors, sensors_.data(), 2);
  m.faults = s.faults;
  m.can_error_frames = s.canErrorFrames;
  count(health_->write(m));
}

}  // namespace explorb::telemetry
