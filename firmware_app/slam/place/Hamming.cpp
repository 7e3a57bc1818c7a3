#include "firmware_app/slam/place/Hamming.hpp"

#include <bit>

namespace explorb::slam::hamming {
namespace {

[[gnu::always_inline]] inline Nearest scan(const std::uint64_t* q, const std::uint64_t* c, std::uint32_t n) noexcept {
  Nearest best{0, 257};
  for (std::uint32_t i = 0; i < n; ++i, c += 4) {
    const int d = std::popcount(q[0] ^ c[0]) + std::popcount(q[1] ^ c[1]) + std::popcount(q[2] ^ c[2]) +
                  std::popcount(q[3] ^ c[3]);
    if (d < best.distance) best = {i, d};
  }
  return best;
}

Nearest portable(const std::uint64_t* q, const std::uint64_t* c, std::uint32_t n) noexcept { return scan(q, c, n); }

using Fn = Nearest (*)(const std::uint64_t*, const std::uint64_t*, std::uint32_t) noexcept;

#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("popcnt")]] Nearest withPopcnt(const std::uint64_t* q, const std::uint64_t* c, std::uint32_t n) noexcept {
  return scan(q, c, n);
}
Fn choose() noexcept {
  __builtin_cpu_init();
  return __builtin_cpu_supports("popcnt") ? withPopcnt : portable;
}
#else
Fn choose() noexcept { return portable; }
#endif

}  // namespace

Nearest nearest(const std::uint64_t* q, const std::uint64_t* centres, std::uint32_t n) noexcept {
  static const Fn fn = choose();
  return fn(q, centres, n);
}

}  // namespace explorb::slam::hamming
