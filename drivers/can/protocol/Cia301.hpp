#pragma once
// CiA 301 communication objects as this system uses them (SPEC section 4), and the frames for
// them. Pure: no I/O, no clock; frames in, frames out.
#include <cstdint>
#include <optional>

#include "drivers/can/CanFrame.hpp"

namespace explorb::can::canopen {

using NodeId = std::uint8_t;  // 1..127

// Function codes of the predefined connection set (COB-ID = function code + node id).
inline constexpr std::uint32_t kNmt = 0x000;
inline constexpr std::uint32_t kSync = 0x080;
inline constexpr std::uint32_t kEmcy = 0x080;  // + node id
inline constexpr std::uint32_t kTpdo1 = 0x180, kRpdo1 = 0x200, kTpdo2 = 0x280, kRpdo2 = 0x300;
inline constexpr std::uint32_t kSdoTx = 0x580, kSdoRx = 0x600;  // server -> client, client -> server
inline constexpr std::uint32_t kHeartbeat = 0x700;

enum class NmtCommand : std::uint8_t {
  Start = 0x01,
  Stop = 0x02,
  PreOperational = 0x80,
  ResetNode = 0x81,
  ResetCommunication = 0x82
};
// Heartbeat states (CiA 301 7.2.8.3.2.1).
enum class NmtState : std::uint8_t { BootUp = 0x00, Stopped = 0x04, Operational = 0x05, PreOperational = 0x7F };

[[nodiscard]] constexpr bool validNode(NodeId id) noexcept { return id >= 1 && id <= 127; }

// NMT command to one node (0 = all nodes).
[[nodiscard]] CanFrame nmtCommand(NmtCommand cmd, NodeId node) noexcept;
[[nodiscard]] CanFrame syncFrame() noexcept;
[[nodiscard]] CanFrame heartbeatFrame(NodeId node, NmtState state) noexcept;

struct Heartbeat {
  NodeId node;
  NmtState state;
};
// A heartbeat (0x700 + id, one byte, a known state); nullopt for anything else.
[[nodiscard]] std::optional<Heartbeat> parseHeartbeat(const CanFrame& f) noexcept;

struct Emergency {
  NodeId node;
  std::uint16_t errorCode;  // 0x0000 = error reset / no error
  std::uint8_t errorRegister;
  std::uint8_t vendor[5];
};
// An EMCY (0x080 + id, 8 bytes); nullopt for SYNC (0x080 itself) and anything else.
[[nodiscard]] std::optional<Emergency> parseEmergency(const CanFrame& f) noexcept;

// Which node's object a frame of the predefined set belongs to: `functionCode` + node.
[[nodiscard]] constexpr std::optional<NodeId> nodeOf(const CanFrame& f, std::uint32_t functionCode) noexcept {
  if (f.extended() || f.error() || (f.id & kRtrFlag) != 0) return std::nullopt;
  const std::uint32_t id = f.canId();
  if (id <= functionCode || id > functionCode + 127) return std::nullopt;
  return static_cast<NodeId>(id - functionCode);
}

// Little-endian fields, as CANopen puts them in PDOs and SDOs.
constexpr void putU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void putU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
[[nodiscard]] constexpr std::uint16_t getU16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | p[1] << 8);
}
[[nodiscard]] constexpr std::uint32_t getU32(const std::uint8_t* p) noexcept {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

}  // namespace explorb::can::canopen
