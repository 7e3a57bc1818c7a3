#pragma once
// CiA 402 (drives and motion control) as both sides of this system use it: the power state
// machine's states as the statusword shows them, the controlword commands, and the objects of
// profile velocity mode. Shared by the master's drive device (drivers/can/device) and the
// emulated drives (sim_bridge/simulator/drives), so both read the same bits the same way.
#include <cstdint>

namespace explorb::can::cia402 {

enum class State : std::uint8_t {
  NotReadyToSwitchOn,
  SwitchOnDisabled,
  ReadyToSwitchOn,
  SwitchedOn,
  OperationEnabled,
  QuickStopActive,
  FaultReactionActive,
  Fault,
};
[[nodiscard]] const char* toString(State s) noexcept;

// Statusword -> state (CiA 402 table 30; bits 0-3, 5, 6).
[[nodiscard]] constexpr State stateOf(std::uint16_t statusword) noexcept {
  if ((statusword & 0x4F) == 0x00) return State::NotReadyToSwitchOn;
  if ((statusword & 0x4F) == 0x40) return State::SwitchOnDisabled;
  if ((statusword & 0x6F) == 0x21) return State::ReadyToSwitchOn;
  if ((statusword & 0x6F) == 0x23) return State::SwitchedOn;
  if ((statusword & 0x6F) == 0x27) return State::OperationEnabled;
  if ((statusword & 0x6F) == 0x07) return State::QuickStopActive;
  if ((statusword & 0x4F) == 0x0F) return State::FaultReactionActive;
  if ((statusword & 0x4F) == 0x08) return State::Fault;
  return State::NotReadyToSwitchOn;
}

// The state's statusword bits (what a drive reports; voltage enabled bit 4 set when powered).
[[nodiscard]] constexpr std::uint16_t statuswordOf(State s) noexcept {
  switch (s) {
    case State::NotReadyToSwitchOn:
      return 0x0000;
    case State::SwitchOnDisabled:
      return 0x0040;
    case State::ReadyToSwitchOn:
      return 0x0031;
    case State::SwitchedOn:
      return 0x0033;
    case State::OperationEnabled:
      return 0x0037;
    case State::QuickStopActive:
      return 0x0017;
    case State::FaultReactionActive:
      return 0x001F;
    case State::Fault:
      return 0x0018;
  }
  return 0;
}

// Statusword bits beyond the state.
inline constexpr std::uint16_t kWarning = 0x0080;  // bit 7
inline constexpr std::uint16_t kRemote = 0x0200;   // bit 9: controlled over the network
inline constexpr std::uint16_t kTargetReached = 0x0400;

// Controlword commands (CiA 402 table 29).
inline constexpr std::uint16_t kShutdown = 0x0006;         // -> ready to switch on
inline constexpr std::uint16_t kSwitchOn = 0x0007;         // -> switched on (also: disable operation)
inline constexpr std::uint16_t kEnableOperation = 0x000F;  // -> operation enabled
inline constexpr std::uint16_t kDisableVoltage = 0x0000;   // -> switch on disabled
inline constexpr std::uint16_t kQuickStop = 0x0002;        // -> quick stop active
inline constexpr std::uint16_t kFaultReset = 0x0080;       // rising edge: fault -> switch on disabled

// Object dictionary entries of profile velocity mode used here.
inline constexpr std::uint16_t kDeviceType = 0x1000;         // u32: 0x00020192 = CiA 402 drive, servo
inline constexpr std::uint16_t kProducerHeartbeat = 0x1017;  // u16, ms
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;  // i8: 3 = profile velocity
inline constexpr std::uint16_t kModesDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;       // i32, counts
inline constexpr std::uint16_t kVelocityActual = 0x606C;       // i32, counts/s
inline constexpr std::uint16_t kProfileAcceleration = 0x6083;  // u32, counts/s^2
inline constexpr std::uint16_t kTargetVelocity = 0x60FF;       // i32, counts/s
inline constexpr std::int8_t kProfileVelocityMode = 3;
inline constexpr std::uint32_t kDeviceTypeServo = 0x00020192;

}  // namespace explorb::can::cia402
