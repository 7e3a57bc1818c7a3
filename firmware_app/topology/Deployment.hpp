#pragma once
// The composition root's wiring (F Prime's topology): builds the scheduler from the task table,
// allocates every pool and queue, creates the tasks and joins them. Components never wire
// themselves; this is the one place that knows who talks to whom.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_app/config/Options.hpp"
#include "firmware_app/tasks/GraphTask.hpp"
#include "firmware_app/tasks/HealthTask.hpp"
#include "firmware_app/tasks/HeartbeatTask.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "firmware_app/tasks/NavigationTask.hpp"
#include "firmware_app/tasks/SensorInputTask.hpp"
#include "firmware_app/tasks/CameraInputTask.hpp"
#include "firmware_app/tasks/LocalMappingTask.hpp"
#include "firmware_app/tasks/LoopClosingTask.hpp"
#include "firmware_app/tasks/MapSnapshotTask.hpp"
#include "firmware_app/tasks/TrackingTask.hpp"
#include "firmware_app/tasks/TelemetryTask.hpp"
#include "firmware_app/topology/TaskTable.hpp"
#include "realtime/queues/MpmcQueue.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "drivers/dds/Participant.hpp"
#include "realtime/startup/Startup.hpp"

namespace explorb::app {

// A budget overrun, reported from the worker thread without blocking.
struct OverrunEvent {
  const rt::TaskSpec* task{nullptr};
  rt::Nanos exec{0};
  rt::Nanos cpu{0};  // of exec, the run's own CPU time
};

class Deployment {
 public:
  explicit Deployment(const Options& options);
  ~Deployment() { stop(); }  // workers stop before the tasks and pools they use are destroyed
  Deployment(const Deployment&) = delete;
  Deployment& operator=(const Deployment&) = delete;

  // Process start-up steps, then the workers. Returns an error text, empty on success.
  [[nodiscard]] std::string start();
  void stop() noexcept;
  // After stop(): how long the workers ran (s), from start() to stop() (which lets the base settle first).
  [[nodiscard]] double ranSeconds() const noexcept { return rt::toSeconds(stoppedAt_ - startedAt_); }
  // After stop(): whether the drives were commanded to zero and disabled (false without drives).
  [[nodiscard]] bool drivesStopped() const noexcept { return drivesStopped_; }

  [[nodiscard]] const rt::Scheduler& scheduler() const noexcept { return *scheduler_; }
  [[nodiscard]] const std::vector<rt::StepResult>& processSteps() const noexcept { return processSteps_; }
  [[nodiscard]] const HeartbeatTask& heartbeat() const noexcept { return heartbeat_; }
  [[nodiscard]] MotorControlTask& motorControl() noexcept { return *motor_; }
  [[nodiscard]] const TrackingTask& tracking() const noexcept { return *tracking_; }
  [[nodiscard]] TrackingTask& tracking() noexcept { return *tracking_; }
  [[nodiscard]] const MotorControlTask& motor() const noexcept { return *motor_; }
  [[nodiscard]] const LocalMappingTask& localMapping() const noexcept { return *localMapping_; }
  [[nodiscard]] const LoopClosingTask& loopClosing() const noexcept { return *loopClosing_; }
  [[nodiscard]] bool placeRecognition() const noexcept { return vocabulary_ != nullptr; }
  [[nodiscard]] const GraphTask& graph() const noexcept { return *graph_; }
  [[nodiscard]] const slam::RgbdCamera& rgbdCamera() const noexcept { return cam_; }
  [[nodiscard]] const Options& options() const noexcept { return options_; }
  [[nodiscard]] const sensors::CameraInput* camera() const noexcept { return camera_.get(); }
  // The DDS participant (nullptr when DDS was refused at start-up).
  [[nodiscard]] const dds::Participant* participant() const noexcept { return participant_ ? &*participant_ : nullptr; }
  [[nodiscard]] const sensors::ScanInput* scans() const noexcept { return scans_.get(); }
  [[nodiscard]] const sensors::ClockInput* clockInput() const noexcept { return clockInput_.get(); }
  [[nodiscard]] NavigationTask& navigation() noexcept { return *navigation_; }
  [[nodiscard]] const NavigationTask& navigation() const noexcept { return *navigation_; }
  [[nodiscard]] const HealthTask& health() const noexcept { return *health_; }
  [[nodiscard]] const TelemetryTask& telemetry() const noexcept { return *telemetry_; }
  // The mission's clock: the simulator's under clock.source rt_clock, else CLOCK_MONOTONIC.
  [[nodiscard]] const rt::Clock& missionClock() const noexcept;
  // Overrun events not yet collected (main thread).
  bool nextOverrun(OverrunEvent& out) noexcept { return overruns_.try_pop(out); }
  [[nodiscard]] std::uint64_t overrunsLost() const noexcept { return overrunsLost_.load(std::memory_order_relaxed); }

 private:
  rt::StepResult startDds();
  rt::StepResult startCan();
  rt::StepResult startSlam();
  rt::StepResult startMission();
  rt::StepResult startTelemetry();

  // The start-up after the process steps (memory, scheduling), in order: each step after the
  // steps it uses (`after`), checked when compiled (Deployment::start). A step whose result has an
  // empty `step` is not a line of the start-up report. A step that must stop the start-up (a
  // configuration error, such as an unreadable route) says why in fatal_.
  std::string fatal_;
  struct StartupStep {
    std::string_view name;
    rt::StepResult (*run)(Deployment&);
    std::array<std::string_view, 3> after;
  };
  template <std::size_t N>
  static constexpr bool inOrder(const StartupStep (&steps)[N]) {
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t k = 0; k < steps[i].after.size(); ++k) {
        bool earlier = steps[i].after[k].empty();
        for (std::size_t j = 0; j < i; ++j) earlier = earlier || steps[j].name == steps[i].after[k];
        if (!earlier) return false;
      }
    }
    return true;
  }
  static void onOverrun(void* self, const rt::TaskSpec& task, rt::Nanos exec, rt::Nanos cpu) noexcept;

  Options options_;
  std::array<rt::WorkerSpec, std::size(table::kWorkers)> workers_{};
  std::vector<rt::StepResult> processSteps_;
  std::optional<dds::Participant> participant_;  // sensors, telemetry, the pose graph
  std::unique_ptr<can::Transport> canBus_;       // the wheel drives' bus, when configured and answering
  std::unique_ptr<MotorControlTask> motor_;
  rt::Mailbox<mapping::Pose2> origins_;  // navigation -> graph_extraction: where the SLAM's world is in the map
  std::unique_ptr<sensors::CameraInput> camera_;  // when slam.enabled and DDS is up
  std::unique_ptr<MappingPool> mappingPool_;
  std::unique_ptr<MappingQueue> mappingJobs_, mappingDone_;
  std::unique_ptr<slam::Vocabulary> vocabulary_;  // null: no place recognition
  std::unique_ptr<LoopPool> loopPool_;
  std::unique_ptr<LoopQueue> loopJobs_, loopDone_;
  std::unique_ptr<LoopClosingTask> loopClosing_;
  std::unique_ptr<DepthObstacleQueue> depthObstacles_;  // camera_input -> navigation
  std::unique_ptr<CameraInputTask> cameraTask_;
  std::unique_ptr<MapSnapshotTask> snapshotTask_;
  std::unique_ptr<TrackingTask> tracking_;
  std::unique_ptr<LocalMappingTask> localMapping_;
  std::unique_ptr<GraphTask> graph_;
  slam::RgbdCamera cam_;
  rt::SimClock simClock_;  // follows rt/clock (clock.source rt_clock)
  std::unique_ptr<sensors::ClockInput> clockInput_;
  std::unique_ptr<sensors::ScanInput> scans_;
  std::unique_ptr<SensorInputTask> sensorInput_;
  std::unique_ptr<NavigationTask> navigation_;
  std::unique_ptr<HealthTask> health_;
  std::unique_ptr<TelemetryTask> telemetry_;
  std::unique_ptr<rt::Scheduler> scheduler_;
  HeartbeatTask heartbeat_;
  rt::MpmcQueue<OverrunEvent> overruns_{64};
  std::atomic<std::uint64_t> overrunsLost_{0};
  bool drivesStopped_{false};
  rt::Nanos startedAt_{0}, stoppedAt_{0};
};

}  // namespace explorb::app
