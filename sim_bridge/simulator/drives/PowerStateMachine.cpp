#include "sim_bridge/simulator/drives/PowerStateMachine.hpp"

namespace explorb::sim::drives {
namespace {

using can::cia402::State;

constexpr std::uint16_t kFaultResetBit = 0x0080;

// The controlword commands (CiA 402 table 29), bit 7 clear.
enum class Command : std::uint8_t { None, Shutdown, SwitchOn, EnableOperation, DisableVoltage, QuickStop };

Command commandOf(std::uint16_t cw) noexcept {
  if ((cw & 0x0002) == 0) return Command::DisableVoltage;        // x x x x x x 0 x
  if ((cw & 0x0006) == 0x0002) return Command::QuickStop;        // x x x x x 0 1 x
  if ((cw & 0x0007) == 0x0006) return Command::Shutdown;         // x x x x x 1 1 0
  if ((cw & 0x000F) == 0x0007) return Command::SwitchOn;         // x x x x 0 1 1 1 (also: disable operation)
  if ((cw & 0x000F) == 0x000F) return Command::EnableOperation;  // x x x x 1 1 1 1
  return Command::None;
}

State next(State s, Command c) noexcept {
  switch (s) {
    case State::SwitchOnDisabled:
      return c == Command::Shutdown ? State::ReadyToSwitchOn : s;
    case State::ReadyToSwitchOn:
      switch (c) {
        case Command::SwitchOn:
          return State::SwitchedOn;
        case Command::EnableOperation:
          return State::OperationEnabled;
        case Command::DisableVoltage:
        case Command::QuickStop:
          return State::SwitchOnDisabled;
        default:
          return s;
      }
    case State::SwitchedOn:
      switch (c) {
        case Command::EnableOperation:
          return State::OperationEnabled;
        case Command::Shutdown:
          return State::ReadyToSwitchOn;
        case Command::DisableVoltage:
        case Command::QuickStop:
          return State::SwitchOnDisabled;
        default:
          return s;
      }
    case State::OperationEnabled:
      switch (c) {
        case Command::SwitchOn:
          return State::SwitchedOn;  // disable operation
        case Command::Shutdown:
          return State::ReadyToSwitchOn;
        case Command::DisableVoltage:
          return State::SwitchOnDisabled;
        case Command::QuickStop:
          return State::QuickStopActive;
        default:
          return s;
      }
    case State::QuickStopActive:
      switch (c) {
        case Command::EnableOperation:
          return State::OperationEnabled;
        case Command::DisableVoltage:
          return State::SwitchOnDisabled;
        default:
          return s;
      }
    case State::NotReadyToSwitchOn:
    case State::FaultReactionActive:
    case State::Fault:
      return s;
  }
  return s;
}

}  // namespace

PowerStateMachine::Event PowerStateMachine::apply(std::uint16_t cw) noexcept {
  const bool risingReset = (cw & kFaultResetBit) != 0 && (controlword_ & kFaultResetBit) == 0;
  controlword_ = cw;
  if ((cw & kFaultResetBit) != 0) {  // while bit 7 is set only the fault reset counts
    if (risingReset && state_ == State::Fault) {
      state_ = State::SwitchOnDisabled;
      return Event::FaultReset;
    }
    return Event::None;
  }
  state_ = next(state_, commandOf(cw));
  return Event::None;
}

void PowerStateMachine::boot() noexcept {
  if (state_ == State::NotReadyToSwitchOn) state_ = State::SwitchOnDisabled;
}

void PowerStateMachine::reset() noexcept {
  state_ = State::NotReadyToSwitchOn;
  controlword_ = 0;
}

void PowerStateMachine::fault() noexcept {
  if (state_ != State::Fault && state_ != State::FaultReactionActive) state_ = State::FaultReactionActive;
}

void PowerStateMachine::faultReactionDone() noexcept {
  if (state_ == State::FaultReactionActive) state_ = State::Fault;
}

void PowerStateMachine::connectionLost() noexcept {
  if (state_ == State::OperationEnabled) state_ = State::QuickStopActive;
}

}  // namespace explorb::sim::drives
