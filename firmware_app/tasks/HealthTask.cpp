#include "firmware_app/tasks/HealthTask.hpp"

#include <cmath>

namespace explorb::app {

void HealthTask::run(const rt::TaskContext& ctx) noexcept {
  r_.stamp = missionClock_.now();
  r_.motorActive = motor_.active();
  if (motor_.status(r_.motor)) {
    const can::Odometry& o = r_.motor.odometry;
    if (haveOdometry_) r_.distance += std::hypot(o.x - lastOdometry_.x, o.y - lastOdometry_.y);
    lastOdometry_ = o;
    haveOdometry_ = true;
  }
  std::uint32_t faults = 0;
  if (r_.motorActive && (r_.motor.mode != can::BaseMode::Running || !r_.motor.left.alive || !r_.motor.right.alive)) {
    faults |= kFaultDrive;
  }
  if (r_.motor.overrunStop) faults |= kFaultBudget;
  if (clockInput_ != nullptr) {
    const rt::Nanos last = clockInput_->lastWall();
    r_.clockAge = last == 0 ? 0.0 : rt::toSeconds(ctx.now - last);
    if (last != 0 && ctx.now - last > clockLostAfter_) {  // heard once, then silent: the simulator is gone
      faults |= kFaultSensor;
      if (!simulatorLost_.exchange(true, std::memory_order_relaxed)) navigation_.requestStop(MissionEnd::SimulatorLost);
    }
  }
  if (scans_ != nullptr && scans_->lastStamp() != 0) {
    r_.scanAge = rt::toSeconds(r_.stamp - scans_->lastStamp());
    if (r_.scanAge > NavigationTask::kStaleS) faults |= kFaultSensor;
  }
  if (tracking_.counters().state.load(std::memory_order_relaxed) == static_cast<int>(slam::TrackingState::Lost)) {
    faults |= kFaultTracking;
  }
  r_.faults = faults;
  faults_.store(faults, std::memory_order_relaxed);
  distance_.store(r_.distance, std::memory_order_relaxed);
  reports_.publish(HealthReport(r_));
}

}  // namespace explorb::app
