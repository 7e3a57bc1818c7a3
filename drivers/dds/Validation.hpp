#pragma once
// Checks every received sample before it reaches the application (SPEC section 8): known
// encodings, sizes consistent with width, height and step, finite numbers, bounded lengths.
// A rejection names the field and what was expected. No allocation: the text is a fixed buffer.
#include <cstddef>
#include <cstdint>

#include "drivers/dds/Types.hpp"

namespace explorb::dds {

struct Verdict {
  bool ok{true};
  char reason[160]{};
  static Verdict accept() noexcept { return {}; }
  [[gnu::format(printf, 1, 2)]] static Verdict reject(const char* fmt, ...) noexcept;
};

// Bounds beyond which a sample is refused even if it is self-consistent.
inline constexpr std::uint32_t kMaxImageSide = 8192;
inline constexpr std::uint32_t kMaxScanBeams = 100000;
inline constexpr std::uint64_t kMaxGridCells = 100'000'000;
inline constexpr std::uint32_t kMaxGraphElements = 1'000'000;
inline constexpr std::uint32_t kMaxFrameIdLength = 256;

// Bytes per pixel of an image encoding, 0 if the encoding is not one this system reads.
[[nodiscard]] std::uint32_t bytesPerPixel(const char* encoding) noexcept;

[[nodiscard]] Verdict validate(const Image& m) noexcept;
[[nodiscard]] Verdict validate(const CameraInfo& m) noexcept;
[[nodiscard]] Verdict validate(const LaserScan& m) noexcept;
[[nodiscard]] Verdict validate(const OccupancyGrid& m) noexcept;
[[nodiscard]] Verdict validate(const PoseStamped& m) noexcept;
[[nodiscard]] Verdict validate(const Twist& m) noexcept;
[[nodiscard]] Verdict validate(const Clock& m) noexcept;
[[nodiscard]] Verdict validate(const State& m) noexcept;
[[nodiscard]] Verdict validate(const PoseGraph& m) noexcept;
[[nodiscard]] Verdict validate(const Frontiers& m) noexcept;
[[nodiscard]] Verdict validate(const Timing& m) noexcept;
[[nodiscard]] Verdict validate(const Health& m) noexcept;
[[nodiscard]] Verdict validate(const Command& m) noexcept;

}  // namespace explorb::dds
