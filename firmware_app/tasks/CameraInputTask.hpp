#pragma once
// camera_input (wq:dds_io, 100 Hz): DDS colour + depth paired into pooled frames, latest wins
// (drivers/sensors/CameraInput.hpp); tracking is woken when a new frame is there.
#include "drivers/sensors/CameraInput.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

class CameraInputTask final : public rt::Runnable {
 public:
  CameraInputTask(sensors::CameraInput* in, rt::TaskNotifier tracking) : in_(in), tracking_(tracking) {}
  void run(const rt::TaskContext&) noexcept override {
    if (in_ != nullptr && in_->poll() > 0) tracking_.notify();
  }

 private:
  sensors::CameraInput* in_;  // null: no camera configured, the task idles
  rt::TaskNotifier tracking_;
};

}  // namespace explorb::app
