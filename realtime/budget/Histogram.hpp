#pragma once
// Fixed-size log-linear histogram of non-negative nanosecond durations (HdrHistogram's idea with
// 16 linear sub-buckets per power of two): 640 buckets cover 0 ns to 73 minutes with a relative
// bucket width of at most 1/16, so a percentile read from it is within 6.25 % of the exact one.
//
// One writer thread records; any thread may read at any time without locks (the counters are
// relaxed atomics, so a reader may see a sample counted in one bucket and not yet in the total).
#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "realtime/time/Time.hpp"

namespace explorb::rt {

class Histogram {
 public:
  static constexpr int kSubBits = 4;
  static constexpr std::size_t kSub = std::size_t{1} << kSubBits;
  static constexpr int kMaxExponent = 42;  // 2^42 ns = 73 minutes; larger values go to the last bucket
  static constexpr std::size_t kBuckets = kSub * (kMaxExponent - kSubBits + 2);

  static constexpr std::size_t bucketOf(Nanos v) noexcept {
    if (v < 0) v = 0;
    const auto u = static_cast<std::uint64_t>(v);
    if (u < kSub) return static_cast<std::size_t>(u);
    const int e = std::bit_width(u) - 1;  // >= kSubBits
    if (e > kMaxExponent) return kBuckets - 1;
    const auto sub = static_cast<std::size_t>((u >> (e - kSubBits)) & (kSub - 1));
    return kSub * static_cast<std::size_t>(e - kSubBits + 1) + sub;
  }
  // The smallest value that falls in bucket b, and the width of the bucket.
  static constexpr Nanos lowerBound(std::size_t b) noexcept {
    if (b < kSub) return static_cast<Nanos>(b);
    const auto e = static_cast<int>(b / kSub) - 1 + kSubBits;
    const auto sub = static_cast<std::uint64_t>(b % kSub);
    return static_cast<Nanos>((kSub + sub) << (e - kSubBits));
  }
  static constexpr Nanos width(std::size_t b) noexcept {
    if (b < kSub) return 1;
    const auto e = static_cast<int>(b / kSub) - 1 + kSubBits;
    return Nanos{1} << (e - kSubBits);
  }

  // Writer side.
  void record(Nanos v) noexcept {
    auto& c = counts_[bucketOf(v)];
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    total_.store(total_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  void reset() noexcept {
    for (auto& c : counts_) c.store(0, std::memory_order_relaxed);
    total_.store(0, std::memory_order_relaxed);
  }

  // Reader side: the value below which a fraction q (0..1) of the samples lie, reported as the
  // middle of its bucket; 0 when empty.
  [[nodiscard]] Nanos quantile(double q) const noexcept {
    std::uint64_t total = 0;
    for (const auto& c : counts_) total += c.load(std::memory_order_relaxed);
    if (total == 0) return 0;
    auto rank = static_cast<std::uint64_t>(q * static_cast<double>(total) + 0.999999);
    if (rank < 1) rank = 1;
    if (rank > total) rank = total;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      seen += counts_[b].load(std::memory_order_relaxed);
      if (seen >= rank) return lowerBound(b) + width(b) / 2;
    }
    return lowerBound(kBuckets - 1);
  }
  [[nodiscard]] std::uint64_t total() const noexcept { return total_.load(std::memory_order_relaxed); }

 private:
  std::array<std::atomic<std::uint32_t>, kBuckets> counts_{};
  std::atomic<std::uint64_t> total_{0};
};

}  // namespace explorb::rt
