#pragma once
// Bounded lock-free multi-producer multi-consumer queue (Dmitry Vyukov's bounded MPMC design):
// each cell carries a sequence number that says whether it is ready for the producer of ticket t
// (seq == t) or for the consumer of ticket t (seq == t + 1). Producers and consumers claim tickets
// with a compare-and-swap on their own cache-line separated counter, so a stalled thread never
// corrupts the queue, and try_push/try_pop never block: they fail when the queue is full/empty.
//
// Capacity is rounded up to a power of two. Storage is allocated once in the constructor; no
// operation after that allocates or takes a lock.
#include <atomic>
#include <bit>
#include <cassert>
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

#include "realtime/queues/CacheLine.hpp"

namespace explorb::rt {

template <typename T>
class MpmcQueue {
  static_assert(std::is_nothrow_destructible_v<T>, "elements must be nothrow destructible");

 public:
  explicit MpmcQueue(std::size_t capacity)
      : mask_(std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity) - 1), cells_(new Cell[mask_ + 1]) {
    for (std::size_t i = 0; i <= mask_; ++i) cells_[i].seq.store(i, std::memory_order_relaxed);
  }
  MpmcQueue(const MpmcQueue&) = delete;
  MpmcQueue& operator=(const MpmcQueue&) = delete;
  ~MpmcQueue() {  // no other thread may use the queue any more: destroy what is left in place
    const std::size_t end = enqueue_.load(std::memory_order_relaxed);
    for (std::size_t pos = dequeue_.load(std::memory_order_relaxed); pos != end; ++pos) {
      cells_[pos & mask_].value()->~T();
    }
  }

  template <typename... Args>
  [[nodiscard]] bool try_emplace(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args...>) {
    std::size_t pos = enqueue_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos & mask_];
      const std::size_t seq = cell.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos);
      if (diff == 0) {
        if (enqueue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          ::new (static_cast<void*>(cell.storage)) T(std::forward<Args>(args)...);
          cell.seq.store(pos + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // the cell still holds the element of a lap ago: full
      } else {
        pos = enqueue_.load(std::memory_order_relaxed);
      }
    }
  }
  [[nodiscard]] bool try_push(const T& v) noexcept(std::is_nothrow_copy_constructible_v<T>) { return try_emplace(v); }
  [[nodiscard]] bool try_push(T&& v) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return try_emplace(std::move(v));
  }

  [[nodiscard]] bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    std::size_t pos = dequeue_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& cell = cells_[pos & mask_];
      const std::size_t seq = cell.seq.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq) - static_cast<std::ptrdiff_t>(pos + 1);
      if (diff == 0) {
        if (dequeue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          T* v = cell.value();
          out = std::move(*v);
          v->~T();
          cell.seq.store(pos + mask_ + 1, std::memory_order_release);
          return true;
        }
      } else if (diff < 0) {
        return false;  // empty
      } else {
        pos = dequeue_.load(std::memory_order_relaxed);
      }
    }
  }

  // A snapshot; exact only when no other thread is pushing or popping.
  [[nodiscard]] std::size_t size_approx() const noexcept {
    const std::size_t e = enqueue_.load(std::memory_order_relaxed);
    const std::size_t d = dequeue_.load(std::memory_order_relaxed);
    return e > d ? e - d : 0;
  }
  [[nodiscard]] std::size_t capacity() const noexcept { return mask_ + 1; }

 private:
  struct alignas(kCacheLine) Cell {
    std::atomic<std::size_t> seq;
    alignas(T) std::byte storage[sizeof(T)];
    T* value() noexcept { return std::launder(reinterpret_cast<T*>(storage)); }
  };

  const std::size_t mask_;
  const std::unique_ptr<Cell[]> cells_;
  alignas(kCacheLine) std::atomic<std::size_t> enqueue_{0};
  alignas(kCacheLine) std::atomic<std::size_t> dequeue_{0};
};

}  // namespace explorb::rt
