#include "drivers/can/transport/Transport.hpp"

namespace explorb::can {

const char* toString(BusState s) noexcept {
  switch (s) {
    case BusState::Active:
      return "active";
    case BusState::ErrorWarning:
      return "error-warning";
    case BusState::ErrorPassive:
      return "error-passive";
    case BusState::BusOff:
      return "bus-off";
    case BusState::Down:
      return "down";
  }
  return "?";
}

}  // namespace explorb::can
