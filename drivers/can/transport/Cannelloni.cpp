#include "drivers/can/transport/Cannelloni.hpp"

namespace explorb::can::cannelloni {

std::size_t encode(std::span<const CanFrame> frames, std::uint8_t sequence, std::span<std::uint8_t> out) noexcept {
  if (frames.empty() || frames.size() > 0xFFFF || out.size() < kHeaderSize) return 0;
  out[0] = kVersion;
  out[1] = kOpData;
  out[2] = sequence;
  out[3] = static_cast<std::uint8_t>(frames.size() >> 8);
  out[4] = static_cast<std::uint8_t>(frames.size());
  std::size_t at = kHeaderSize;
  for (const CanFrame& f : frames) {
    const std::size_t len = f.len;
    if (len > kMaxDataLength || at + 5 + len > out.size()) return 0;
    out[at] = static_cast<std::uint8_t>(f.id >> 24);
    out[at + 1] = static_cast<std::uint8_t>(f.id >> 16);
    out[at + 2] = static_cast<std::uint8_t>(f.id >> 8);
    out[at + 3] = static_cast<std::uint8_t>(f.id);
    out[at + 4] = static_cast<std::uint8_t>(len);
    at += 5;
    for (std::size_t k = 0; k < len; ++k) out[at + k] = f.data[k];
    at += len;
  }
  return at;
}

}  // namespace explorb::can::cannelloni
