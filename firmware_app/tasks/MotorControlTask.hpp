#pragma once
// motor_control (100 Hz, wq:rate_ctrl): the wheel drives' control cycle. Each run takes the
// frames the bus has (bounded), runs one BaseController cycle with the newest velocity command
// and sends the cycle's frames: only cyclic traffic (RPDOs, SYNC, heartbeat) on this path; the
// SDO configuration happened at start-up (drivers/can/device/DriveSetup). Commands come in and
// status goes out through latest-wins mailboxes, so no other task ever waits on this one.
// Without a bus (can.transport none, or the drives not configured) it idles. If its own cycle
// overruns the budget `kOverrunsToStop` times in a row, it holds a quick stop for good (SPEC
// section 8: repeated overruns of motor_control stop the robot); a restart releases it.
#include <array>
#include <atomic>
#include <cstdint>

#include "drivers/can/device/BaseController.hpp"
#include "drivers/can/transport/Transport.hpp"
#include "firmware_app/tasks/OdometryHistory.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/sched/Task.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::app {

struct MotorStatus {
  rt::Nanos stamp{0};
  can::BaseMode mode{can::BaseMode::Enabling};
  can::WheelState left, right;
  can::Odometry odometry;
  can::BaseCounters counters;
  can::TransportStatus bus;
  bool overrunStop{false};  // stopped for good: the cycle overran its budget kOverrunsToStop times in a row
};

// The tasks that read the wheel odometry, each through its own latest-wins mailbox.
enum class OdometryReader : std::uint8_t { Navigation, Tracking };

class MotorControlTask final : public rt::Runnable {
 public:
  static constexpr int kMaxFramesPerCycle = 64;  // a flooded bus cannot stretch a cycle
  static constexpr int kOverrunsToStop = 3;

  // `protocol`: the clock of the drives' CANopen timing (heartbeat timeouts, command ages, ramps):
  // simulation time when the drives are emulated by a simulator that may run slower than real time.
  MotorControlTask(can::Transport* bus, const can::BaseControllerOptions& o, rt::Nanos budget = rt::kNanosPerMilli,
                   const rt::Clock* protocol = nullptr)
      : bus_(bus), controller_(o), budget_(budget), protocol_(protocol) {}

  // Any thread: the newest command wins.
  void command(const can::VelocityCommand& c) noexcept { commands_.publish(c); }
  // Any one reader thread: the newest status since the last call.
  [[nodiscard]] bool status(MotorStatus& out) noexcept { return status_.take(out); }
  // One thread per reader: the newest wheel odometry since its last call, stamped with the protocol clock.
  [[nodiscard]] bool odometry(OdometryReader r, StampedOdometry& out) noexcept {
    return odometry_[static_cast<std::size_t>(r)].take(out);
  }
  [[nodiscard]] bool active() const noexcept { return bus_ != nullptr; }
  // After the workers stopped: the base's counters.
  [[nodiscard]] const can::BaseCounters& counters() const noexcept { return controller_.counters(); }

  void run(const rt::TaskContext& ctx) noexcept override;
  // After the workers stopped (main thread): zero velocity and shutdown to both drives.
  void stopDrives() noexcept;

 private:
  void cycle(rt::Nanos now) noexcept;

  can::Transport* bus_;
  can::BaseController controller_;
  rt::Mailbox<can::VelocityCommand> commands_;
  rt::Mailbox<MotorStatus> status_;
  std::array<rt::Mailbox<StampedOdometry>, 2> odometry_;
  can::VelocityCommand command_;
  can::FrameBuffer out_;
  rt::Nanos budget_;
  const rt::Clock* protocol_;  // null: the trigger clock
  int overrunsInARow_{0};
  bool overrunStop_{false};
};

}  // namespace explorb::app
