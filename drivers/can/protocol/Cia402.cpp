#include "drivers/can/protocol/Cia402.hpp"

namespace explorb::can::cia402 {

const char* toString(State s) noexcept {
  switch (s) {
    case State::NotReadyToSwitchOn:
      return "not ready to switch on";
    case State::SwitchOnDisabled:
      return "switch on disabled";
    case State::ReadyToSwitchOn:
      return "ready to switch on";
    case State::SwitchedOn:
      return "switched on";
    case State::OperationEnabled:
      return "operation enabled";
    case State::QuickStopActive:
      return "quick stop active";
    case State::FaultReactionActive:
      return "fault reaction active";
    case State::Fault:
      return "fault";
  }
  return "?";
}

}  // namespace explorb::can::cia402
