#pragma once
// An element type that counts its constructions and destructions, to prove that a container
// destroys exactly what it constructed.
#include <atomic>
#include <cstdint>

namespace explorb::test {

struct Counted {
  static inline std::atomic<long> live{0};
  static inline std::atomic<long> constructed{0};

  Counted() noexcept : value(0) { born(); }
  explicit Counted(std::uint64_t v) noexcept : value(v) { born(); }
  Counted(const Counted& o) noexcept : value(o.value) { born(); }
  Counted(Counted&& o) noexcept : value(o.value) { born(); }
  Counted& operator=(const Counted&) noexcept = default;
  Counted& operator=(Counted&&) noexcept = default;
  ~Counted() { live.fetch_sub(1, std::memory_order_relaxed); }

  static void reset() noexcept {
    live = 0;
    constructed = 0;
  }
  std::uint64_t value;

 private:
  static void born() noexcept {
    live.fetch_add(1, std::memory_order_relaxed);
    constructed.fetch_add(1, std::memory_order_relaxed);
  }
};

}  // namespace explorb::test
