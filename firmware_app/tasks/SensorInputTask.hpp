#pragma once
// sensor_input (wq:dds_io, 100 Hz): takes the lidar's scans and the simulator's clock from DDS
// (drivers/sensors/ScanInput.hpp) off the real-time workers. Either may be absent.
#include "drivers/sensors/ScanInput.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

class SensorInputTask final : public rt::Runnable {
 public:
  SensorInputTask(sensors::ScanInput* scans, sensors::ClockInput* clock) : scans_(scans), clock_(clock) {}
  void run(const rt::TaskContext&) noexcept override {
    if (clock_ != nullptr) (void)clock_->poll();
    if (scans_ != nullptr) (void)scans_->poll();
  }

 private:
  sensors::ScanInput* scans_;
  sensors::ClockInput* clock_;
};

}  // namespace explorb::app
