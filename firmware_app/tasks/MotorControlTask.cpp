#include "firmware_app/tasks/MotorControlTask.hpp"

#include "realtime/time/Clock.hpp"

namespace explorb::app {

void MotorControlTask::cycle(rt::Nanos now) noexcept {
  can::CanFrame f;
  for (int i = 0; i < kMaxFramesPerCycle && bus_->receive(f, 0); ++i) controller_.onFrame(f, now);
  (void)commands_.take(command_);  // keeps the last one when nothing new came (its stamp ages)
  out_.clear();
  controller_.cycle(now, command_, out_, bus_->status().state);     // error-passive, bus-off, down: a stop
  for (const can::CanFrame& frame : out_) (void)bus_->send(frame);  // drops are counted by the transport
}

void MotorControlTask::run(const rt::TaskContext& ctx) noexcept {
  if (bus_ == nullptr) return;
  const rt::Nanos start = rt::monotonicNow();
  const rt::Nanos now = protocol_ != nullptr ? protocol_->now() : ctx.now;
  cycle(now);
  overrunsInARow_ = rt::monotonicNow() - start > budget_ ? overrunsInARow_ + 1 : 0;
  if (overrunsInARow_ >= kOverrunsToStop && !overrunStop_) {
    overrunStop_ = true;
    controller_.holdStop(true);  // from the next cycle on
  }
  MotorStatus s;
  s.overrunStop = overrunStop_;
  s.stamp = now;
  s.mode = controller_.mode();
  s.left = controller_.left();
  s.right = controller_.right();
  s.odometry = controller_.odometry();
  s.counters = controller_.counters();
  s.bus = bus_->status();
  for (auto& m : odometry_) m.publish(StampedOdometry{now, s.odometry});
  status_.publish(std::move(s));
}

void MotorControlTask::stopDrives() noexcept {
  if (bus_ == nullptr) return;
  const rt::Nanos now = protocol_ != nullptr ? protocol_->now() : rt::monotonicNow();
  controller_.disable();
  command_ = {};
  cycle(now);
}

}  // namespace explorb::app
