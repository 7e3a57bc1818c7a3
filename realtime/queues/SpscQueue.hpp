#pragma once
// Wait-free bounded single-producer single-consumer ring (after rigtorp/SPSCQueue and
// moodycamel::ReaderWriterQueue).
//
// Contract: exactly one thread calls the producer side (try_push, try_emplace) and exactly one
// thread calls the consumer side (front, pop, try_pop) at any time. size()/empty() may be called
// from either side and are a snapshot.
//
// Storage for `capacity` elements is allocated once in the constructor; no operation after that
// allocates, blocks, or takes a lock. Indices are cache-line separated, and each side keeps a
// cached copy of the other side's index so that the shared line is read only when the cached copy
// says the ring looks full (producer) or empty (consumer). Acquire/release ordering only.
#include <atomic>
#include <cassert>
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

#include "realtime/queues/CacheLine.hpp"

namespace explorb::rt {

template <typename T>
class SpscQueue {
  static_assert(std::is_nothrow_destructible_v<T>, "elements must be nothrow destructible");
  // Slots start on a cache line, so a slot the consumer reads never shares a line with the slot
  // the producer writes next unless elements are smaller than a line.
  static constexpr std::size_t kStorageAlign = alignof(T) > kCacheLine ? alignof(T) : kCacheLine;

 public:
  explicit SpscQueue(std::size_t capacity) : capacity_(capacity), slots_(capacity + 1), storage_(allocate(slots_)) {
    assert(capacity >= 1);
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;
  ~SpscQueue() {  // no other thread may use the queue any more: destroy what is left in place
    const std::size_t end = write_.load(std::memory_order_acquire);
    for (std::size_t i = read_.load(std::memory_order_relaxed); i != end; i = increment(i)) slot(i)->~T();
    ::operator delete (storage_, std::align_val_t{kStorageAlign});
  }

  // Producer side.
  template <typename... Args>
  [[nodiscard]] bool try_emplace(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args...>) {
    const std::size_t write = write_.load(std::memory_order_relaxed);
    const std::size_t next = increment(write);
    if (next == read_cache_) {
      read_cache_ = read_.load(std::memory_order_acquire);
      if (next == read_cache_) return false;
    }
    ::new (slot(write)) T(std::forward<Args>(args)...);
    write_.store(next, std::memory_order_release);
    return true;
  }
  [[nodiscard]] bool try_push(const T& v) noexcept(std::is_nothrow_copy_constructible_v<T>) { return try_emplace(v); }
  [[nodiscard]] bool try_push(T&& v) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return try_emplace(std::move(v));
  }

  // Consumer side: the oldest element, or nullptr when empty. Valid until pop().
  [[nodiscard]] T* front() noexcept {
    const std::size_t read = read_.load(std::memory_order_relaxed);
    if (read == write_cache_) {
      write_cache_ = write_.load(std::memory_order_acquire);
      if (read == write_cache_) return nullptr;
    }
    return slot(read);
  }
  // Removes the element front() returned. Precondition: front() != nullptr.
  void pop() noexcept {
    const std::size_t read = read_.load(std::memory_order_relaxed);
    assert(read != write_.load(std::memory_order_acquire) && "pop() on an empty SpscQueue");
    slot(read)->~T();
    read_.store(increment(read), std::memory_order_release);
  }
  // Moves the oldest element into `out`. False when empty.
  [[nodiscard]] bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    T* f = front();
    if (f == nullptr) return false;
    out = std::move(*f);
    pop();
    return true;
  }

  [[nodiscard]] std::size_t size() const noexcept {
    const std::size_t w = write_.load(std::memory_order_acquire);
    const std::size_t r = read_.load(std::memory_order_acquire);
    return w >= r ? w - r : w + slots_ - r;
  }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

 private:
  static T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kStorageAlign}));
  }
  T* slot(std::size_t i) noexcept { return std::launder(storage_ + i); }
  std::size_t increment(std::size_t i) const noexcept { return i + 1 == slots_ ? 0 : i + 1; }

  const std::size_t capacity_;
  const std::size_t slots_;  // one slot stays empty to tell full from empty
  T* const storage_;

  alignas(kCacheLine) std::atomic<std::size_t> write_{0};
  std::size_t read_cache_{0};  // producer's copy of read_
  alignas(kCacheLine) std::atomic<std::size_t> read_{0};
  std::size_t write_cache_{0};  // consumer's copy of write_ (the class is padded to a line)
};

}  // namespace explorb::rt
