#pragma once
// The cannelloni UDP wire format, version 2 (SPEC section 4): a 5-byte header (version = 2,
// op code DATA = 0, sequence number, frame count u16), then the frames: can_id (u32 with Linux's
// EFF/RTR/ERR bits), len (u8; bit 0x80 marks CAN FD, then a flags byte follows), len data bytes.
// Big-endian throughout. Pure functions over caller buffers: no I/O, no allocation.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/CanFrame.hpp"

namespace explorb::can::cannelloni {

inline constexpr std::uint8_t kVersion = 2;
inline constexpr std::uint8_t kOpData = 0;
inline constexpr std::size_t kHeaderSize = 5;
inline constexpr std::size_t kMaxFrameSize = 4 + 1 + 1 + 64;  // id, len, FD flags, FD payload
inline constexpr std::uint8_t kFdFlag = 0x80;

// Encodes `frames` as one datagram into `out`; the number of bytes written, or 0 when `out` is too
// small, there are no frames or more than 65535, or a frame's len exceeds 8.
std::size_t encode(std::span<const CanFrame> frames, std::uint8_t sequence, std::span<std::uint8_t> out) noexcept;

struct DecodeResult {
  std::size_t frames{0};   // classic frames handed to the sink
  std::size_t skipped{0};  // well-formed frames this classic-CAN system does not take (CAN FD)
  bool malformed{false};   // wrong version or op code, zero count, truncated, or len > 8 (classic)
  std::uint8_t sequence{0};
};

// Decodes one datagram, calling sink(const CanFrame&) for each classic frame. A truncated frame ends
// the datagram (the frames before it are delivered) and marks it malformed, as cannelloni does.
template <typename Sink>
DecodeResult decode(std::span<const std::uint8_t> in, Sink&& sink) noexcept;

namespace detail {
inline std::uint32_t be32(const std::uint8_t* p) noexcept {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}
}  // namespace detail

template <typename Sink>
DecodeResult decode(std::span<const std::uint8_t> in, Sink&& sink) noexcept {
  DecodeResult r;
  if (in.size() < kHeaderSize || in[0] != kVersion || in[1] != kOpData) {
    r.malformed = true;
    return r;
  }
  r.sequence = in[2];
  const std::size_t count = std::size_t{in[3]} << 8 | in[4];
  if (count == 0) {
    r.malformed = true;
    return r;
  }
  std::size_t at = kHeaderSize;
  for (std::size_t i = 0; i < count; ++i) {
    if (at + 5 > in.size()) {
      r.malformed = true;
      return r;
    }
    CanFrame f;
    f.id = detail::be32(&in[at]);
    const std::uint8_t lenByte = in[at + 4];
    at += 5;
    const bool fd = (lenByte & kFdFlag) != 0;
    const std::size_t len = lenByte & 0x7F;
    if (fd) at += 1;  // the FD flags byte
    if ((!fd && len > kMaxDataLength) || len > 64 || at + len > in.size()) {
      r.malformed = true;
      return r;
    }
    if (fd) {
      ++r.skipped;
    } else {
      f.len = static_cast<std::uint8_t>(len);
      for (std::size_t k = 0; k < len; ++k) f.data[k] = in[at + k];
      sink(static_cast<const CanFrame&>(f));
      ++r.frames;
    }
    at += len;
  }
  return r;
}

}  // namespace explorb::can::cannelloni
