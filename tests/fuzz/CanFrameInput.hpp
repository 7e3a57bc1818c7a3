#pragma once
// The CAN harnesses' input: a sequence of 13-byte records, each one classic frame as the transports
// hand it up: identifier (u32 little-endian, with Linux's EFF/RTR/ERR flag bits), len, 8 data
// bytes. len is taken as it comes (0..255): a decoder must not trust it beyond 8.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "drivers/can/CanFrame.hpp"

namespace explorb::fuzz {

inline constexpr std::size_t kFrameRecord = 4 + 1 + 8;

// Calls fn(const CanFrame&) for each whole record of the input.
template <typename Fn>
void forEachFrame(const std::uint8_t* data, std::size_t size, Fn&& fn) {
  for (; size >= kFrameRecord; data += kFrameRecord, size -= kFrameRecord) {
    can::CanFrame f;
    f.id = static_cast<std::uint32_t>(data[0]) | static_cast<std::uint32_t>(data[1]) << 8 |
           static_cast<std::uint32_t>(data[2]) << 16 | static_cast<std::uint32_t>(data[3]) << 24;
    f.len = data[4];
    std::memcpy(f.data.data(), data + 5, 8);
    fn(static_cast<const can::CanFrame&>(f));
  }
}

}  // namespace explorb::fuzz
