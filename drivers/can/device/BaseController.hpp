#pragma once
// The differential base on its two CiA 402 drives, as the motor_control task runs it every
// cycle (100 Hz): frames in (TPDOs, heartbeats, EMCYs), then one cycle out (RPDO1 per drive with
// controlword and target velocity, SYNC, the master's heartbeat), with the safety rules of SPEC
// section 8:
//   - no fresh velocity command for `commandTimeout` (100 ms): the drives are commanded to zero;
//   - a drive's heartbeat lost (250 ms) or an EMCY from it: both drives quick-stop (the base stops
//     straight), the faulted one is reset (Cia402Drive's paced, limited resets) and both are
//     re-enabled once every drive is back and enabled;
//   - the bus error-passive, bus-off or down (the transport's state, given each cycle): both drives
//     quick-stop, as for a drive fault; they are re-enabled once the bus has been error-active
//     (or warning) again for `busRecovery`;
//   - a drive that reboots (a boot-up or pre-operational heartbeat after it was operational) gets
//     its set-up again and NMT start (DriveRestart), then the enable sequence; both quick-stop
//     meanwhile. A set-up that fails latches the stop;
//   - malformed frames from the drives' COB-IDs are counted and ignored.
// Pure: no I/O, clock injected, no allocation. Start-up configuration (SDO, NMT start) is
// configureDrives() in DriveSetup.hpp; this class assumes the drives are operational.
#include <array>
#include <cstdint>

#include "drivers/can/FrameBuffer.hpp"
#include "drivers/can/device/Cia402Drive.hpp"
#include "drivers/can/device/DiffBase.hpp"
#include "drivers/can/device/DriveRestart.hpp"
#include "drivers/can/protocol/HeartbeatConsumer.hpp"
#include "drivers/can/protocol/Pdo.hpp"
#include "drivers/can/transport/Transport.hpp"

namespace explorb::can {

struct BaseControllerOptions {
  canopen::NodeId leftNode{1}, rightNode{2};
  canopen::NodeId masterNode{0x7F};  // the master's own heartbeat id (0x700 + 0x7F)
  BaseGeometry geometry;
  rt::Nanos cycle{10 * rt::kNanosPerMilli};
  rt::Nanos commandTimeout{100 * rt::kNanosPerMilli};
  rt::Nanos heartbeatTimeout{250 * rt::kNanosPerMilli};
  rt::Nanos masterHeartbeatPeriod{100 * rt::kNanosPerMilli};
  rt::Nanos busRecovery{500 * rt::kNanosPerMilli};  // five heartbeat periods of a good bus before moving again
  Cia402Drive::Options drive;
  DriveSetupOptions setup;  // a rebooted drive's set-up (the same as at start-up)
};

struct VelocityCommand {
  double v{0}, w{0};
  rt::Nanos stamp{-rt::kNever};  // when the command was made; stale ones are not obeyed
  // Zero now, not down the ramp: a safety stop (the commander cannot see); the drives decelerate
  // on their own profile.
  bool halt{false};
};

enum class BaseMode : std::uint8_t {
  Enabling,  // drives on their way to operation enabled
  Running,   // both enabled, following commands
  Stopping,  // a fault: quick stop until every drive is back
  Latched,   // a drive stays in fault after its resets, or the stop is held: stopped until released
};
[[nodiscard]] const char* toString(BaseMode m) noexcept;

struct WheelState {
  bool alive{false};
  cia402::State state{cia402::State::NotReadyToSwitchOn};
  std::int32_t velocity{0}, position{0};  // counts/s, counts (from TPDO1/TPDO2)
  std::uint32_t emergencies{0};
  std::uint16_t lastErrorCode{0};
  bool faulted{false};  // an EMCY or a lost heartbeat since the drive was last enabled
};

struct BaseCounters {
  std::uint64_t cycles{0}, staleCommands{0}, quickStops{0}, heartbeatLosses{0}, emergencies{0}, malformed{0};
  std::uint64_t busFaults{0};                    // the bus went error-passive, bus-off or down
  std::uint64_t reboots{0}, restartFailures{0};  // drives that rebooted; set-ups of them that failed
  // The longest time from a lost drive's last heartbeat to the cycle that quick-stopped the base
  // for it (SPEC section 8: the heartbeat consumer time plus one control period at most).
  rt::Nanos worstHeartbeatStop{0};
};

class BaseController {
 public:
  explicit BaseController(const BaseControllerOptions& o = {}) noexcept;

  // Every frame received since the last cycle.
  void onFrame(const CanFrame& f, rt::Nanos now) noexcept;
  // One control cycle at `now` following `cmd`, on a bus in state `bus`; appends the frames to send to `out`.
  void cycle(rt::Nanos now, const VelocityCommand& cmd, FrameBuffer& out, BusState bus = BusState::Active) noexcept;
  // Disables both drives (shutdown) from the next cycle on, e.g. before the program exits.
  void disable() noexcept { disabled_ = true; }
  // Quick stop held until released (e.g. the control task itself keeps overrunning its budget).
  void holdStop(bool hold) noexcept { held_ = hold; }
  void clearFaultLatch() noexcept;

  [[nodiscard]] BaseMode mode() const noexcept { return mode_; }
  // The bus stops the base: in trouble now, or not yet good for busRecovery.
  [[nodiscard]] bool busStop() const noexcept { return busStop_; }
  [[nodiscard]] const WheelState& left() const noexcept { return wheels_[0]; }
  [[nodiscard]] const WheelState& right() const noexcept { return wheels_[1]; }
  [[nodiscard]] const Odometry& odometry() const noexcept { return base_.odometry(); }
  [[nodiscard]] const BaseCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] WheelTargets lastTargets() const noexcept { return targets_; }

 private:
  int wheelOf(canopen::NodeId node) const noexcept;
  void updateMode(rt::Nanos now) noexcept;
  void updateBus(BusState bus, rt::Nanos now) noexcept;
  // A drive that rebooted since it was last operational: its restart begins.
  void watchReboots() noexcept;

  BaseControllerOptions o_;
  std::array<canopen::NodeId, 2> nodes_;  // left, right: the order of every per-wheel array here
  DiffBase base_;
  canopen::HeartbeatConsumer heartbeats_;
  std::array<Cia402Drive, 2> drives_;
  std::array<DriveRestart, 2> restarts_;
  std::array<bool, 2> wasOperational_{}, restartFailed_{};
  std::array<std::uint32_t, 2> bootUps_{};
  std::array<WheelState, 2> wheels_{};
  std::array<bool, 2> freshPosition_{};
  std::array<rt::Nanos, 2> lastEmergency_{-rt::kNever, -rt::kNever};
  BaseMode mode_{BaseMode::Enabling};
  bool disabled_{false};
  bool held_{false};
  bool busStop_{false};
  rt::Nanos busGoodSince_{0};  // the bus error-active (or warning) since
  rt::Nanos nextMasterHeartbeat_{0};
  rt::Nanos lastOdometry_{-1};
  WheelTargets targets_;
  BaseCounters counters_;
};

}  // namespace explorb::can
