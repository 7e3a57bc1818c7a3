#pragma once
// The drive side of the wheel-drive CAN link (SPEC section 4): what a real CiA 301 + CiA 402
// motor controller in profile velocity mode does, for the simulator and for tests of the master.
//   - NMT slave: boots (boot-up 0x700 + id, data 0x00) into pre-operational; start / stop /
//     enter pre-operational / reset node / reset communication; heartbeat every 0x1017 ms.
//   - Expedited SDO server (0x600 + id -> 0x580 + id) over a small object dictionary, in
//     pre-operational and operational.
//   - Operational: RPDO1 (controlword + target velocity) in; on every SYNC TPDO1 (statusword +
//     velocity actual) then TPDO2 (position actual) out.
//   - The CiA 402 power state machine (PowerStateMachine) and the motor (MotorModel).
//   - Communication loss (0x6007 abort connection option code 3, quick stop): in operation enabled,
//     when neither RPDO1 nor SYNC arrived for commLossMs, the drive quick-stops on its own.
//   - Fault injection for tests of the master (Fault).
// Pure: no I/O, the clock injected (rt::Nanos on every call), frames out through a FrameBuffer;
// nothing allocates after construction, nothing throws.
//
// Units: velocities in encoder counts/s (0x60FF, 0x606C), accelerations in counts/s^2 (0x6083),
// positions in counts (0x6064, two's complement low 32 bits of an unwrapped counter). Counts are
// the motor's own direction; which way a wheel turns forward is the user's (the master's) business.
#include <cstdint>

#include "drivers/can/CanFrame.hpp"
#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/protocol/Cia402.hpp"
#include "drivers/can/protocol/Sdo.hpp"
#include "realtime/time/Time.hpp"
#include "sim_bridge/simulator/drives/FrameBuffer.hpp"
#include "sim_bridge/simulator/drives/MotorModel.hpp"
#include "sim_bridge/simulator/drives/PowerStateMachine.hpp"

namespace explorb::sim::drives {

struct DriveParams {
  can::canopen::NodeId node{1};
  double countsPerRev{4096};  // encoder counts per wheel revolution
  double timeConstant{0.05};  // s, first-order velocity response
  // counts/s^2, the boot value of 0x6083 (profile acceleration). 30000 counts/s^2 = 46 rad/s^2 of
  // the wheel = 1.6 m/s^2 at a 0.035 m rim: with tau = 0.05 s a step to 0.2 m/s (3725 counts/s)
  // is within 2 % after 0.22 s and within 0.5 % after 0.29 s; the base's own 0.7 m/s^2 limit
  // (SPEC section 6), applied by the master, stays the one that shapes the motion.
  double maxAcceleration{30000};
  // counts/s^2 (0x6085 on a real drive): quick stop and every state without an enabled power
  // stage. 60000 counts/s^2 stops 0.2 m/s in 62 ms, well inside SPEC section 8's 200 ms.
  double quickStopDeceleration{60000};
  std::int32_t initialPosition{0};  // counts
  std::uint16_t heartbeatMs{100};   // boot value of 0x1017 (0: no heartbeat)
  // Boot value of 0x6060. 0 = no mode: the drive enables but holds the motor at 0 until the
  // master writes 3 (profile velocity), as SPEC section 4 says it does at start-up.
  std::int8_t modeOfOperation{0};
  // Communication-loss watchdog, ms of drive time (0: off). In operation enabled, when neither an
  // RPDO1 nor a SYNC arrived for this long (counted from the last of them, or from entering
  // operation enabled), the drive does what a real one does on a lost master (0x6007 = 3): target
  // velocity 0 and quick stop active, counted as commLoss; the master's enable operation recovers it.
  // 250 ms: 25 periods of the master's 100 Hz SYNC, as long as the master waits for a heartbeat.
  std::uint16_t commLossMs{250};
};

enum class Fault : std::uint8_t {
  StopHeartbeat,  // heartbeats stop; everything else works
  Emergency,      // over-current: EMCY 0x2310 / register 0x01, fault reaction -> fault
  Silent,         // off the bus: sends nothing, ignores everything; the motor stops (connection lost)
  Garbage,        // the next poll also sends a burst of malformed frames
  Recover,        // ends StopHeartbeat and Silent
  Reboot,         // a power cycle: the set-up lost (mode of operation, heartbeat period), deaf for
                  // kRebootMs, then boot-up and pre-operational, as at power-on
};
inline constexpr int kRebootMs = 50;

// EMCY error codes this drive sends (CiA 301 table 21, CiA 402).
inline constexpr std::uint16_t kEmcyErrorReset = 0x0000;
inline constexpr std::uint16_t kEmcyOverCurrent = 0x2310;  // continuous over-current, device output side

struct DriveCounters {
  std::uint64_t framesSeen{0};   // every frame handed to onFrame
  std::uint64_t nmtCommands{0};  // NMT commands for this node (or all) that were applied
  std::uint64_t syncs{0};        // SYNCs answered with TPDOs
  std::uint64_t rpdos{0};        // RPDO1s applied
  std::uint64_t sdoRequests{0};  // SDO requests answered (including aborts)
  std::uint64_t sdoAborts{0};
  std::uint64_t malformed{0};    // NMT / SYNC / RPDO1 / SDO frames of this node with a wrong length
  std::uint64_t ignored{0};      // frames not for this node, or not served in the current NMT state
  std::uint64_t heartbeats{0};   // heartbeats produced (boot-up included)
  std::uint64_t emergencies{0};  // EMCY frames produced (error resets included)
  std::uint64_t garbage{0};      // malformed frames produced on purpose
  std::uint64_t commLoss{0};     // quick stops for want of RPDO1 and SYNC (DriveParams::commLossMs)
};

class EmulatedDrive {
 public:
  // Boots at the first poll at or after `start`: until then the node is initialising and deaf.
  explicit EmulatedDrive(const DriveParams& params, rt::Nanos start = 0) noexcept;

  // Every frame seen on the bus, at `now` (the motor is advanced to `now` first).
  void onFrame(const can::CanFrame& frame, rt::Nanos now, FrameBuffer& out) noexcept;
  // Advances the motor to `now`, boots, produces due heartbeats and injected faults. Returns when
  // the drive next needs a poll (rt::kNever: only when frames arrive).
  rt::Nanos poll(rt::Nanos now, FrameBuffer& out) noexcept;
  // Takes effect at the next poll (Emergency, Garbage) or at once (the others).
  void inject(Fault fault) noexcept;

  [[nodiscard]] can::canopen::NodeId node() const noexcept { return params_.node; }
  [[nodiscard]] const DriveParams& params() const noexcept { return params_; }
  [[nodiscard]] can::cia402::State state() const noexcept { return power_.state(); }
  // BootUp until the first boot finished.
  [[nodiscard]] can::canopen::NmtState nmtState() const noexcept { return nmt_; }
  [[nodiscard]] std::uint16_t statusword() const noexcept;
  [[nodiscard]] std::uint16_t controlword() const noexcept { return power_.controlword(); }
  [[nodiscard]] std::int32_t targetVelocity() const noexcept { return targetVelocity_; }
  [[nodiscard]] std::int8_t modeOfOperation() const noexcept { return modeOfOperation_; }
  [[nodiscard]] std::uint16_t heartbeatMs() const noexcept { return heartbeatMs_; }
  [[nodiscard]] std::int32_t velocityCounts() const noexcept;  // 0x606C, counts/s (rounded)
  [[nodiscard]] std::int32_t positionCounts() const noexcept { return motor_.positionActual(); }  // 0x6064
  [[nodiscard]] std::int64_t positionUnwrapped() const noexcept { return motor_.position(); }
  [[nodiscard]] double wheelVelocity() const noexcept;  // rad/s
  [[nodiscard]] double wheelAngle() const noexcept;     // rad, unwrapped, counts / countsPerRev * 2 pi
  [[nodiscard]] const MotorModel& motor() const noexcept { return motor_; }
  [[nodiscard]] const DriveCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool silent() const noexcept { return silent_; }
  [[nodiscard]] bool heartbeatStopped() const noexcept { return heartbeatStopped_; }

 private:
  void advance(rt::Nanos now) noexcept;
  void moveMotor(rt::Nanos to) noexcept;
  // When the communication-loss watchdog fires (rt::kNever when it is not armed).
  [[nodiscard]] rt::Nanos commLossAt() const noexcept;
  void heardMaster() noexcept { lastMasterAt_ = lastUpdate_; }
  void settle() noexcept;  // fault reaction active -> fault once the motor stands still
  void boot(rt::Nanos now, FrameBuffer& out) noexcept;
  void resetApplication() noexcept;
  void onNmt(const can::CanFrame& f, rt::Nanos now, FrameBuffer& out) noexcept;
  void onSync(const can::CanFrame& f, FrameBuffer& out) noexcept;
  void onRpdo1(const can::CanFrame& f, FrameBuffer& out) noexcept;
  void onSdo(const can::CanFrame& f, rt::Nanos now, FrameBuffer& out) noexcept;
  can::canopen::SdoResponse upload(can::canopen::SdoAddress a) const noexcept;
  can::canopen::SdoResponse download(const can::canopen::SdoRequest& r, rt::Nanos now, FrameBuffer& out) noexcept;
  void applyControlword(std::uint16_t cw, FrameBuffer& out) noexcept;
  void leaveOperational() noexcept;
  void raiseEmergency(FrameBuffer& out) noexcept;
  void sendEmergency(std::uint16_t code, std::uint8_t errorRegister, FrameBuffer& out) noexcept;
  void produceHeartbeat(rt::Nanos now, FrameBuffer& out) noexcept;
  void restartHeartbeat(rt::Nanos now) noexcept;
  void sendGarbage(FrameBuffer& out) noexcept;
  void send(const can::CanFrame& f, FrameBuffer& out) noexcept;
  [[nodiscard]] bool canSendEmergency() const noexcept;
  std::uint32_t nextRandom() noexcept;

  DriveParams params_;
  MotorModel motor_;
  PowerStateMachine power_;
  can::canopen::NmtState nmt_{can::canopen::NmtState::BootUp};
  rt::Nanos bootAt_;
  rt::Nanos lastUpdate_;
  rt::Nanos nextHeartbeat_{rt::kNever};
  rt::Nanos lastMasterAt_;  // the last RPDO1 or SYNC, or entering operation enabled
  std::uint16_t heartbeatMs_;
  std::int32_t targetVelocity_{0};
  std::int8_t modeOfOperation_;
  std::uint32_t profileAcceleration_;
  bool errorActive_{false};  // an EMCY was sent and not yet reset
  bool heartbeatStopped_{false}, silent_{false}, emergencyPending_{false}, garbagePending_{false};
  bool rebootPending_{false};
  std::uint32_t rng_;
  DriveCounters counters_;
};

}  // namespace explorb::sim::drives
