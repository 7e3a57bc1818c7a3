#include "drivers/can/protocol/Cia301.hpp"

namespace explorb::can::canopen {

CanFrame nmtCommand(NmtCommand cmd, NodeId node) noexcept {
  CanFrame f;
  f.id = kNmt;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(cmd);
  f.data[1] = node;
  return f;
}

CanFrame syncFrame() noexcept {
  CanFrame f;
  f.id = kSync;
  return f;
}

CanFrame heartbeatFrame(NodeId node, NmtState state) noexcept {
  CanFrame f;
  f.id = kHeartbeat + node;
  f.len = 1;
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

std::optional<Heartbeat> parseHeartbeat(const CanFrame& f) noexcept {
  const auto node = nodeOf(f, kHeartbeat);
  if (!node || f.len != 1) return std::nullopt;
  const std::uint8_t s = f.data[0] & 0x7F;  // bit 7 is the toggle of node guarding
  switch (static_cast<NmtState>(s)) {
    case NmtState::BootUp:
    case NmtState::Stopped:
    case NmtState::Operational:
    case NmtState::PreOperational:
      return Heartbeat{*node, static_cast<NmtState>(s)};
  }
  return std::nullopt;
}

std::optional<Emergency> parseEmergency(const CanFrame& f) noexcept {
  const auto node = nodeOf(f, kEmcy);
  if (!node || f.len != 8) return std::nullopt;
  Emergency e{*node, getU16(&f.data[0]), f.data[2], {}};
  for (int i = 0; i < 5; ++i) e.vendor[i] = f.data[3 + i];
  return e;
}

}  // namespace explorb::can::canopen
