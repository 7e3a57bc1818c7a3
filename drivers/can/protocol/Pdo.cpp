#include "drivers/can/protocol/Pdo.hpp"

namespace explorb::can::canopen {
namespace {

bool is(const CanFrame& f, std::uint32_t functionCode, NodeId node, std::uint8_t len) noexcept {
  const auto n = nodeOf(f, functionCode);
  return n && *n == node && f.len == len;
}

CanFrame wordAndLong(std::uint32_t cobId, std::uint16_t word, std::int32_t value) noexcept {
  CanFrame f;
  f.id = cobId;
  f.len = 6;
  putU16(&f.data[0], word);
  putU32(&f.data[2], static_cast<std::uint32_t>(value));
  return f;
}

}  // namespace

CanFrame encode(NodeId node, const Rpdo1& p) noexcept {
  return wordAndLong(kRpdo1 + node, p.controlword, p.targetVelocity);
}
CanFrame encode(NodeId node, const Tpdo1& p) noexcept {
  return wordAndLong(kTpdo1 + node, p.statusword, p.velocityActual);
}

CanFrame encode(NodeId node, const Tpdo2& p) noexcept {
  CanFrame f;
  f.id = kTpdo2 + node;
  f.len = 4;
  putU32(&f.data[0], static_cast<std::uint32_t>(p.positionActual));
  return f;
}

std::optional<Rpdo1> decodeRpdo1(const CanFrame& f, NodeId node) noexcept {
  if (!is(f, kRpdo1, node, 6)) return std::nullopt;
  return Rpdo1{getU16(&f.data[0]), static_cast<std::int32_t>(getU32(&f.data[2]))};
}

std::optional<Tpdo1> decodeTpdo1(const CanFrame& f, NodeId node) noexcept {
  if (!is(f, kTpdo1, node, 6)) return std::nullopt;
  return Tpdo1{getU16(&f.data[0]), static_cast<std::int32_t>(getU32(&f.data[2]))};
}

std::optional<Tpdo2> decodeTpdo2(const CanFrame& f, NodeId node) noexcept {
  if (!is(f, kTpdo2, node, 4)) return std::nullopt;
  return Tpdo2{static_cast<std::int32_t>(getU32(&f.data[0]))};
}

}  // namespace explorb::can::canopen
