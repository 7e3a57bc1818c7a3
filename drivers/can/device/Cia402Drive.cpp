#include "drivers/can/device/Cia402Drive.hpp"

namespace explorb::can {

using cia402::State;

void Cia402Drive::onStatusword(std::uint16_t statusword) noexcept {
  state_ = cia402::stateOf(statusword);
  known_ = true;
  if (state_ == State::OperationEnabled) resetsInARow_ = 0;  // it worked: the next fault gets fresh attempts
}

std::uint16_t Cia402Drive::towardsEnabled(rt::Nanos now) noexcept {
  switch (state_) {
    case State::SwitchOnDisabled:
      return cia402::kShutdown;
    case State::ReadyToSwitchOn:
      return cia402::kSwitchOn;
    case State::SwitchedOn:
    case State::OperationEnabled:
    case State::QuickStopActive:
      return cia402::kEnableOperation;
    case State::Fault:
      if ((last_ & cia402::kFaultReset) != 0) return cia402::kDisableVoltage;  // end the edge
      if (resetsInARow_ >= options_.maxFaultResets || now - lastResetAt_ < options_.faultResetInterval) {
        return cia402::kDisableVoltage;
      }
      ++resetsInARow_;
      lastResetAt_ = now;
      return cia402::kFaultReset;
    case State::NotReadyToSwitchOn:
    case State::FaultReactionActive:
      return cia402::kDisableVoltage;  // wait for the drive
  }
  return cia402::kDisableVoltage;
}

std::uint16_t Cia402Drive::controlword(rt::Nanos now) noexcept {
  std::uint16_t cw = cia402::kDisableVoltage;
  if (known_) {
    switch (goal_) {
      case Goal::Enabled:
        cw = towardsEnabled(now);
        break;
      case Goal::QuickStop:
        // Quick stop where the drive is powered; elsewhere it is already not driving.
        cw = state_ == State::OperationEnabled || state_ == State::QuickStopActive ? cia402::kQuickStop
                                                                                   : cia402::kDisableVoltage;
        break;
      case Goal::Disabled:
        cw = state_ == State::OperationEnabled ? cia402::kShutdown : cia402::kDisableVoltage;
        break;
    }
  }
  last_ = cw;
  return cw;
}

}  // namespace explorb::can
