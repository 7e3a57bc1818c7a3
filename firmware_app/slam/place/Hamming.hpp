#pragma once
// The inner loop of the vocabulary's descent and training: the nearest of n 256-bit centres to a
// descriptor in Hamming distance, by 64-bit popcounts. Baseline x86-64 (what the build targets)
// has no popcount instruction, so std::popcount would be a libgcc call per word; on x86-64 a copy
// compiled for the instruction is chosen once at first use when the CPU has it (a plain function
// pointer: an ifunc resolver, as target_clones makes, crashes under ThreadSanitizer).
// Internal to firmware_app/slam/place.
#include <cstdint>

namespace explorb::slam::hamming {

struct Nearest {
  std::uint32_t index;  // of the centre; ties go to the lowest index
  int distance;         // bits, 0..256
};

// centres: n >= 1 centres of 4 words each, contiguous. q: 4 words.
[[nodiscard]] Nearest nearest(const std::uint64_t* q, const std::uint64_t* centres, std::uint32_t n) noexcept;

}  // namespace explorb::slam::hamming
