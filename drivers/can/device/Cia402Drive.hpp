#pragma once
// The master's view of one CiA 402 drive: from the statuswords it reports (TPDO1) and what the
// application wants (enabled, quick stop, disabled), the controlword for the next RPDO1. Runs
// the enable sequence (shutdown 0x06, switch on 0x07, enable operation 0x0F), quick stop, and
// fault reset (a rising edge of bit 7) at most `maxFaultResets` times in a row before it gives up
// and leaves the drive in fault for a person to look at. Pure; clock injected.
#include <cstdint>

#include "drivers/can/protocol/Cia402.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::can {

class Cia402Drive {
 public:
  enum class Goal : std::uint8_t { Disabled, Enabled, QuickStop };
  struct Options {
    int maxFaultResets{3};
    rt::Nanos faultResetInterval{500 * rt::kNanosPerMilli};  // between two reset attempts
  };

  Cia402Drive() noexcept : Cia402Drive(Options{}) {}
  explicit Cia402Drive(const Options& o) noexcept : options_(o) {}

  void onStatusword(std::uint16_t statusword) noexcept;
  void setGoal(Goal g) noexcept { goal_ = g; }
  // The controlword to send now (call once per cycle: it tracks the fault-reset edge).
  [[nodiscard]] std::uint16_t controlword(rt::Nanos now) noexcept;
  // A drive that reports nothing any more (heartbeat lost): its state is unknown until it does.
  void forget() noexcept { known_ = false; }

  [[nodiscard]] cia402::State state() const noexcept { return state_; }
  [[nodiscard]] bool known() const noexcept { return known_; }
  [[nodiscard]] bool enabled() const noexcept { return known_ && state_ == cia402::State::OperationEnabled; }
  [[nodiscard]] Goal goal() const noexcept { return goal_; }
  [[nodiscard]] int faultResets() const noexcept { return resetsInARow_; }
  // The retry limit was reached: no more fault resets until clearFaultLatch().
  [[nodiscard]] bool faultLatched() const noexcept {
    return resetsInARow_ >= options_.maxFaultResets && state_ == cia402::State::Fault;
  }
  void clearFaultLatch() noexcept { resetsInARow_ = 0; }

 private:
  std::uint16_t towardsEnabled(rt::Nanos now) noexcept;

  Options options_;
  cia402::State state_{cia402::State::NotReadyToSwitchOn};
  bool known_{false};
  Goal goal_{Goal::Disabled};
  std::uint16_t last_{0};
  int resetsInARow_{0};
  rt::Nanos lastResetAt_{-rt::kNever};
};

}  // namespace explorb::can
