#pragma once
// The CiA 402 power state machine of a drive (CiA 402 figure 8), driven by the controlword:
//   switch on disabled --shutdown 0x06--> ready to switch on --switch on 0x07--> switched on
//   --enable operation 0x0F--> operation enabled (0x0F also straight from ready to switch on);
//   disable operation 0x07 -> switched on; shutdown 0x06 -> ready to switch on;
//   quick stop ((cw & 0x06) == 0x02): operation enabled -> quick stop active, which holds until
//   enable operation (back to enabled) or disable voltage; from ready/switched on -> switch on disabled;
//   disable voltage ((cw & 0x02) == 0) -> switch on disabled;
//   fault reset (rising edge of bit 7) in fault -> switch on disabled.
// Faults come from the drive itself (fault() -> fault reaction active -> faultReactionDone() -> fault).
#include <cstdint>

#include "drivers/can/protocol/Cia402.hpp"

namespace explorb::sim::drives {

class PowerStateMachine {
 public:
  enum class Event : std::uint8_t { None, FaultReset };

  [[nodiscard]] can::cia402::State state() const noexcept { return state_; }
  [[nodiscard]] std::uint16_t controlword() const noexcept { return controlword_; }
  // True in the states where the power stage drives the motor to the target.
  [[nodiscard]] bool operationEnabled() const noexcept { return state_ == can::cia402::State::OperationEnabled; }

  // A new controlword (RPDO1 or SDO 0x6040). FaultReset when it left fault (the caller reports it).
  Event apply(std::uint16_t controlword) noexcept;
  // Self-test done after boot: not ready to switch on -> switch on disabled.
  void boot() noexcept;
  // Application reset (NMT reset node): not ready to switch on, controlword history cleared.
  void reset() noexcept;
  // A fault detected by the drive: -> fault reaction active (not from fault states).
  void fault() noexcept;
  // The fault reaction (stopping) finished: fault reaction active -> fault.
  void faultReactionDone() noexcept;
  // The master's connection was lost (NMT left operational, drive off the bus): the reaction of
  // abort connection option code 3, quick stop: operation enabled -> quick stop active.
  void connectionLost() noexcept;

 private:
  can::cia402::State state_{can::cia402::State::NotReadyToSwitchOn};
  std::uint16_t controlword_{0};
};

}  // namespace explorb::sim::drives
