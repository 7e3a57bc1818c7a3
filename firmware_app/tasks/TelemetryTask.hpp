#pragma once
// telemetry (SPEC section 3: 5 Hz, budget 10 ms, wq:lp_default): the robot's state to the ground.
// rt/explorb/state every run (5 Hz), rt/explorb/timing and rt/explorb/health every fifth (1 Hz).
// The pose graph has its own publisher (graph_extraction). Messages are built in storage fixed at
// start-up; Cyclone serialises them on this low-priority worker, off the real-time paths.
#include <optional>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Types.hpp"
#include "firmware_app/tasks/HealthTask.hpp"
#include "realtime/sched/Scheduler.hpp"

namespace explorb::app {

struct TelemetryWriters {
  std::optional<dds::Writer<dds::State>> state;
  std::optional<dds::Writer<dds::Timing>> timing;
  std::optional<dds::Writer<dds::Health>> health;
};

class TelemetryTask final : public rt::Runnable {
 public:
  TelemetryTask(TelemetryWriters writers, const rt::Scheduler& scheduler, NavigationTask& navigation,
                HealthTask& health, const TrackingTask& tracking, const sensors::CameraInput* camera,
                const sensors::ScanInput* scans);
  void run(const rt::TaskContext& ctx) noexcept override;
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t failed() const noexcept { return failed_.load(std::memory_order_relaxed); }

 private:
  void publishState(rt::Nanos stamp);
  void publishTiming(rt::Nanos stamp);
  void publishHealth(rt::Nanos stamp);
  void count(const dds::Status& s) noexcept;

  TelemetryWriters w_;
  const rt::Scheduler& scheduler_;
  NavigationTask& navigation_;
  HealthTask& health_;
  const TrackingTask& tracking_;
  const sensors::CameraInput* camera_;
  const sensors::ScanInput* scans_;
  MissionStatus mission_;
  HealthReport report_;
  std::vector<explorb_msgs_msg_dds__TaskTiming_> tasks_;
  std::vector<explorb_msgs_msg_dds__DriveHealth_> drives_;
  std::vector<explorb_msgs_msg_dds__SensorHealth_> sensors_;
  unsigned runs_{0};
  std::atomic<std::uint64_t> published_{0}, failed_{0};
};

}  // namespace explorb::app
