#pragma once
// Latest-wins mailbox for one producer and one consumer (a triple buffer), for camera frames and
// other streams where a stale sample is worthless: the producer never waits and never fails, the
// consumer always gets the newest sample published since its last take, and every sample that was
// overwritten before the consumer took it is counted in drops().
//
// Three slots are constructed up front; publish() moves into the producer's slot and swaps it with
// the middle one in a single atomic exchange, take() swaps the middle one with the consumer's. No
// operation allocates, blocks or locks (beyond what T's move assignment does: use pool handles or
// other cheap-to-move payloads).
#include <array>
#include <atomic>
#include <cstdint>
#include <utility>

#include "realtime/queues/CacheLine.hpp"

namespace explorb::rt {

template <typename T>
class Mailbox {
 public:
  Mailbox() = default;
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  // Producer side.
  void publish(T&& v) noexcept(std::is_nothrow_move_assignable_v<T>) {
    slots_[back_] = std::move(v);
    const std::uint8_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    if ((previous & kFresh) != 0) drops_.fetch_add(1, std::memory_order_relaxed);
    back_ = previous & kIndex;
    published_.fetch_add(1, std::memory_order_relaxed);
  }
  void publish(const T& v) {
    T copy = v;
    publish(std::move(copy));
  }

  // Consumer side: moves the newest unseen sample into `out`; false if nothing new was published.
  [[nodiscard]] bool take(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    out = std::move(slots_[front_]);
    return true;
  }

  // Samples overwritten before they were taken, and samples published; either side may read them.
  [[nodiscard]] std::uint64_t drops() const noexcept { return drops_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  std::array<T, 3> slots_{};
  alignas(kCacheLine) std::uint8_t back_{0};                 // producer-owned slot
  alignas(kCacheLine) std::atomic<std::uint8_t> middle_{1};  // shared slot index | fresh bit
  alignas(kCacheLine) std::uint8_t front_{2};                // consumer-owned slot
  alignas(kCacheLine) std::atomic<std::uint64_t> drops_{0};
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace explorb::rt
