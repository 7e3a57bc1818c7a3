#pragma once
#include <cstddef>

namespace explorb::rt {

// Destructive interference size, fixed at 64 bytes: std::hardware_destructive_interference_size
// varies with compiler flags (GCC warns that it is not ABI-stable), and every x86-64 and arm64
// core this runs on has 64-byte lines.
inline constexpr std::size_t kCacheLine = 64;

}  // namespace explorb::rt
