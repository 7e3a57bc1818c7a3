// Fuzzes the cannelloni UDP codec (drivers/can/transport/Cannelloni.hpp): any datagram decodes
// without reading past it, every delivered frame is a classic one (len <= 8), and the frames it
// delivers encode to a datagram that decodes to the same frames (the codec is its own inverse).
// Seeds: datagrams the project's encoder makes (SeedWriter.cpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "drivers/can/transport/Cannelloni.hpp"

using namespace explorb::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<CanFrame> frames;
  const auto r = cannelloni::decode(std::span<const std::uint8_t>(data, size), [&](const CanFrame& f) {
    if (f.len > kMaxDataLength) __builtin_trap();
    frames.push_back(f);
  });
  if (r.frames != frames.size()) __builtin_trap();
  if (frames.empty() || frames.size() > 65535) return 0;
  std::vector<std::uint8_t> out(cannelloni::kHeaderSize + frames.size() * cannelloni::kMaxFrameSize);
  const std::size_t n = cannelloni::encode(frames, r.sequence, out);
  if (n == 0) __builtin_trap();
  std::vector<CanFrame> again;
  const auto r2 =
      cannelloni::decode(std::span<const std::uint8_t>(out.data(), n), [&](const CanFrame& f) { again.push_back(f); });
  if (r2.malformed || r2.sequence != r.sequence || again != frames) __builtin_trap();
  return 0;
}
