#pragma once
// Bringing back a drive that rebooted (SPEC section 8): a boot-up or pre-operational heartbeat
// from a drive that was running means it lost its set-up (mode of operation, heartbeat period),
// so that drive's set-up (DriveSetup's steps: the same SDO transfers as at start-up) is run again
// and it is started (NMT start); the base then brings it to operation enabled as after any fault.
// Non-blocking, for motor_control's cycle: at most one SDO request in flight, each answer taken
// from the frames the cycle hands in, a lost answer retried up to `attempts` times. No allocation.
#include <cstdint>

#include "drivers/can/FrameBuffer.hpp"
#include "drivers/can/device/DriveSetup.hpp"
#include "drivers/can/protocol/SdoClient.hpp"

namespace explorb::can {

class DriveRestart {
 public:
  enum class Status : std::uint8_t { Idle, Working, Done, Failed };

  DriveRestart(canopen::NodeId node, const DriveSetupOptions& o) noexcept;
  // The drive rebooted: its set-up from the first step (a restart under way starts over).
  void begin() noexcept;
  // The frames since the last cycle: its SDO answers. True when `f` was one.
  bool onFrame(const CanFrame& f) noexcept;
  // One control cycle: the next request (or the NMT start) into `out`. Done once started; Failed
  // when a step's answer was wrong or never came (`error()` says which object).
  Status cycle(rt::Nanos now, FrameBuffer& out) noexcept;

  [[nodiscard]] Status status() const noexcept { return status_; }
  [[nodiscard]] bool active() const noexcept { return status_ == Status::Working; }
  // The failed step's object index (0 when none failed).
  [[nodiscard]] std::uint16_t failedObject() const noexcept { return failedObject_; }

 private:
  canopen::NodeId node_;
  std::array<SetupStep, kSetupSteps> steps_;
  int attempts_;
  canopen::SdoClient client_;
  Status status_{Status::Idle};
  std::size_t step_{0};
  int tries_{0};
  bool sent_{false};  // the current step's request is out
  std::uint16_t failedObject_{0};
};

}  // namespace explorb::can
