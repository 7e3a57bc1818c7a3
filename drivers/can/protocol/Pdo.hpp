#pragma once
// The process data objects of the two wheel drives (SPEC section 4), fixed mappings:
//   RPDO1 0x200 + id: controlword 0x6040 (u16) + target velocity 0x60FF (i32)   master -> drive
//   TPDO1 0x180 + id: statusword 0x6041 (u16) + velocity actual 0x606C (i32)    drive -> master, on SYNC
//   TPDO2 0x280 + id: position actual 0x6064 (i32)                              drive -> master, on SYNC
// Decoders check the COB-ID and the exact length: a frame of the wrong size is malformed, not data.
#include <cstdint>
#include <optional>

#include "drivers/can/protocol/Cia301.hpp"

namespace explorb::can::canopen {

struct Rpdo1 {
  std::uint16_t controlword{0};
  std::int32_t targetVelocity{0};  // drive units (counts/s or rpm per the drive's 0x60FF scaling)
};
struct Tpdo1 {
  std::uint16_t statusword{0};
  std::int32_t velocityActual{0};
};
struct Tpdo2 {
  std::int32_t positionActual{0};  // encoder counts, wraps at 2^32
};

[[nodiscard]] CanFrame encode(NodeId node, const Rpdo1& p) noexcept;
[[nodiscard]] CanFrame encode(NodeId node, const Tpdo1& p) noexcept;
[[nodiscard]] CanFrame encode(NodeId node, const Tpdo2& p) noexcept;
[[nodiscard]] std::optional<Rpdo1> decodeRpdo1(const CanFrame& f, NodeId node) noexcept;
[[nodiscard]] std::optional<Tpdo1> decodeTpdo1(const CanFrame& f, NodeId node) noexcept;
[[nodiscard]] std::optional<Tpdo2> decodeTpdo2(const CanFrame& f, NodeId node) noexcept;

}  // namespace explorb::can::canopen
