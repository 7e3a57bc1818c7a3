#pragma once
// telemetry (SPEC section 3: 5 Hz, budget 10 ms, wq:lp_default): the robot's state to the ground.
// rt/explorb/state every run (5 Hz), rt/explorb/timing and rt/explorb/health every fifth (1 Hz),
// through telemetry/RobotTelemetry. Thin glue: this task reads the other tasks into plain samples;
// the messages and their writers are telemetry/'s. The pose graph has its own writer
// (graph_extraction).
#include <atomic>
#include <cstdint>

#include "firmware_app/tasks/HealthTask.hpp"
#include "firmware_app/telemetry/RobotTelemetry.hpp"
#include "realtime/sched/Scheduler.hpp"

namespace explorb::app {

class TelemetryTask final : public rt::Runnable {
 public:
  // `participant`: null without DDS (the task then writes nothing).
  TelemetryTask(const dds::Participant* participant, const rt::Scheduler& scheduler, NavigationTask& navigation,
                HealthTask& health, const TrackingTask& tracking, const sensors::CameraInput* camera,
                const sensors::ScanInput* scans);
  void run(const rt::TaskContext& ctx) noexcept override;
  [[nodiscard]] std::uint64_t published() const noexcept {
    return out_.counters().published.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t failed() const noexcept { return out_.counters().failed.load(std::memory_order_relaxed); }

 private:
  [[nodiscard]] telemetry::StateSample state() const noexcept;
  [[nodiscard]] telemetry::HealthSample health() const noexcept;

  telemetry::RobotTelemetry out_;
  const rt::Scheduler& scheduler_;
  NavigationTask& navigation_;
  HealthTask& health_;
  const TrackingTask& tracking_;
  const sensors::CameraInput* camera_;
  const sensors::ScanInput* scans_;
  MissionStatus mission_;
  HealthReport report_;
  unsigned runs_{0};
};

}  // namespace explorb::app
