#pragma once
// Preallocated pool of large payloads (camera frames, scans): all `count` objects are constructed
// at start-up and reused, so nothing is allocated per frame. acquire() hands out a move-only
// PoolPtr that returns the object to the pool when it is destroyed; handles move through the
// realtime queues like any value. The free list is a lock-free stack of slot indices (Treiber's,
// with a version tag beside the head index against ABA), so any thread may acquire and release,
// and a release never fails.
//
// The pool must outlive every handle it gave out. Objects come back as they were left (no reset):
// the producer overwrites what it uses.
#include <atomic>
#include <cassert>
#include <cstdint>
#include <memory>
#include <utility>

#include "realtime/queues/CacheLine.hpp"

namespace explorb::rt {

template <typename T>
class ObjectPool;

template <typename T>
class PoolPtr {
 public:
  PoolPtr() noexcept = default;
  PoolPtr(PoolPtr&& o) noexcept : pool_(std::exchange(o.pool_, nullptr)), index_(o.index_) {}
  PoolPtr& operator=(PoolPtr&& o) noexcept {
    if (this != &o) {
      reset();
      pool_ = std::exchange(o.pool_, nullptr);
      index_ = o.index_;
    }
    return *this;
  }
  PoolPtr(const PoolPtr&) = delete;
  PoolPtr& operator=(const PoolPtr&) = delete;
  ~PoolPtr() { reset(); }

  void reset() noexcept {
    if (pool_ != nullptr) std::exchange(pool_, nullptr)->release(index_);
  }
  [[nodiscard]] explicit operator bool() const noexcept { return pool_ != nullptr; }
  T& operator*() const noexcept { return pool_->at(index_); }
  T* operator->() const noexcept { return &pool_->at(index_); }
  T* get() const noexcept { return pool_ ? &pool_->at(index_) : nullptr; }

 private:
  friend class ObjectPool<T>;
  PoolPtr(ObjectPool<T>* pool, std::uint32_t index) noexcept : pool_(pool), index_(index) {}
  ObjectPool<T>* pool_{nullptr};
  std::uint32_t index_{0};
};

template <typename T>
class ObjectPool {
 public:
  // Constructs `count` objects, each as T(args...). Start-up only.
  template <typename... Args>
  explicit ObjectPool(std::uint32_t count, const Args&... args)
      : next_(std::make_unique<std::atomic<std::uint32_t>[]>(count)) {
    objects_.reset(static_cast<T*>(::operator new (sizeof(T) * count, std::align_val_t{alignof(T)})));
    for (std::uint32_t i = 0; i < count; ++i) {
      ::new (static_cast<void*>(objects_.get() + i)) T(args...);
      next_[i].store(i + 1 == count ? kNone : i + 1, std::memory_order_relaxed);
    }
    head_.store(pack(count == 0 ? kNone : 0, 0), std::memory_order_release);
    available_.store(count, std::memory_order_relaxed);
    count_ = count;
  }
  ObjectPool(const ObjectPool&) = delete;
  ObjectPool& operator=(const ObjectPool&) = delete;
  ~ObjectPool() {
    assert(available() == count_ && "ObjectPool destroyed while handles are still out");
    for (std::uint32_t i = 0; i < count_; ++i) objects_[i].~T();
  }

  // A free object, or an empty handle when all are in use (the caller counts that as a drop).
  [[nodiscard]] PoolPtr<T> acquire() noexcept {
    std::uint64_t head = head_.load(std::memory_order_acquire);
    for (;;) {
      const std::uint32_t index = indexOf(head);
      if (index == kNone) {
        exhausted_.fetch_add(1, std::memory_order_relaxed);
        return {};
      }
      // next_[index] may be rewritten by a thread that popped and pushed `index` meanwhile; then
      // the tag has moved on and the CAS fails, so the stale value is never installed.
      const std::uint32_t next = next_[index].load(std::memory_order_relaxed);
      if (head_.compare_exchange_weak(head, pack(next, tagOf(head) + 1), std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        available_.fetch_sub(1, std::memory_order_relaxed);
        return PoolPtr<T>(this, index);
      }
    }
  }

  [[nodiscard]] std::uint32_t size() const noexcept { return count_; }
  [[nodiscard]] std::size_t available() const noexcept { return available_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t exhausted() const noexcept { return exhausted_.load(std::memory_order_relaxed); }

 private:
  friend class PoolPtr<T>;
  struct Delete {
    void operator()(T* p) const noexcept { ::operator delete (p, std::align_val_t{alignof(T)}); }
  };
  T& at(std::uint32_t i) noexcept { return objects_[i]; }
  void release(std::uint32_t i) noexcept {
    std::uint64_t head = head_.load(std::memory_order_relaxed);
    do {
      next_[i].store(indexOf(head), std::memory_order_relaxed);
    } while (!head_.compare_exchange_weak(head, pack(i, tagOf(head) + 1), std::memory_order_release,
                                          std::memory_order_relaxed));
    available_.fetch_add(1, std::memory_order_relaxed);
  }

  static constexpr std::uint32_t kNone = UINT32_MAX;
  static constexpr std::uint64_t pack(std::uint32_t index, std::uint32_t tag) noexcept {
    return (std::uint64_t{tag} << 32) | index;
  }
  static constexpr std::uint32_t indexOf(std::uint64_t v) noexcept { return static_cast<std::uint32_t>(v); }
  static constexpr std::uint32_t tagOf(std::uint64_t v) noexcept { return static_cast<std::uint32_t>(v >> 32); }

  std::unique_ptr<std::atomic<std::uint32_t>[]> next_;  // free-list links, one per object
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{pack(kNone, 0)};
  alignas(kCacheLine) std::atomic<std::uint32_t> available_{0};
  std::unique_ptr<T[], Delete> objects_;
  std::uint32_t count_{0};
  std::atomic<std::uint64_t> exhausted_{0};
};

}  // namespace explorb::rt
