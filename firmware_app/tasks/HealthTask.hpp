#pragma once
// health (SPEC section 3: 10 Hz, budget 1 ms, wq:lp_default): the robot's faults in one place.
// It is motor_control's status reader (drive states, heartbeats, EMCY, odometry: the distance
// travelled), watches the simulator's clock in wall time under clock.source rt_clock (simulation
// time stops with the simulator, so only wall time can tell it is gone: then the mission ends and
// the base stops), and publishes a report for telemetry. Streams that stop are handled where the
// velocity is made (NavigationTask: stale pose or scan = zero velocity); health only reports them.
#include <atomic>
#include <cstdint>

#include "drivers/sensors/ScanInput.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "firmware_app/tasks/NavigationTask.hpp"
#include "realtime/queues/Mailbox.hpp"

namespace explorb::app {

// Health.msg's fault bits.
inline constexpr std::uint32_t kFaultDrive = 1, kFaultSensor = 2, kFaultTracking = 4, kFaultBudget = 8;

struct HealthReport {
  rt::Nanos stamp{0};
  MotorStatus motor;
  bool motorActive{false};
  double distance{0};  // m, wheel odometry
  double clockAge{0};  // s of wall time since the last rt/clock (rt_clock only)
  double scanAge{0};   // s of mission time since the last scan
  std::uint32_t faults{0};
};

class HealthTask final : public rt::Runnable {
 public:
  // `clock` / `scans` null when absent; `clockInput` only under clock.source rt_clock.
  HealthTask(MotorControlTask& motor, NavigationTask& navigation, const sensors::ClockInput* clockInput,
             const sensors::ScanInput* scans, const TrackingTask& tracking, const rt::Clock& missionClock,
             double clockLostAfterS)
      : motor_(motor),
        navigation_(navigation),
        clockInput_(clockInput),
        scans_(scans),
        tracking_(tracking),
        missionClock_(missionClock),
        clockLostAfter_(rt::fromSeconds(clockLostAfterS)) {}
  void run(const rt::TaskContext& ctx) noexcept override;
  [[nodiscard]] bool report(HealthReport& out) noexcept { return reports_.take(out); }  // one reader (telemetry)
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_.load(std::memory_order_relaxed); }
  [[nodiscard]] double distance() const noexcept { return distance_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool simulatorLost() const noexcept { return simulatorLost_.load(std::memory_order_relaxed); }

 private:
  MotorControlTask& motor_;
  NavigationTask& navigation_;
  const sensors::ClockInput* clockInput_;
  const sensors::ScanInput* scans_;
  const TrackingTask& tracking_;
  const rt::Clock& missionClock_;
  rt::Nanos clockLostAfter_;
  HealthReport r_;
  bool haveOdometry_{false};
  can::Odometry lastOdometry_;
  rt::Mailbox<HealthReport> reports_;
  std::atomic<std::uint32_t> faults_{0};
  std::atomic<double> distance_{0};
  std::atomic<bool> simulatorLost_{false};
};

}  // namespace explorb::app
