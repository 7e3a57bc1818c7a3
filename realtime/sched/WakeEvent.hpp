#pragma once
// Wakes one worker thread: notify() from any thread (never blocks, one futex syscall only when the
// worker is actually asleep); waitUntil() sleeps until notified or until an absolute
// CLOCK_MONOTONIC deadline (FUTEX_WAIT_BITSET, so there is no drift from relative sleeps).
// A notification that arrives while the worker is awake is kept and ends its next wait at once.
#include <atomic>
#include <cstdint>

#include "realtime/time/Time.hpp"

namespace explorb::rt {

class WakeEvent {
 public:
  void notify() noexcept;
  // Returns true if woken by notify(), false if the deadline passed. kNever waits without a deadline.
  bool waitUntil(Nanos monotonicDeadline) noexcept;

 private:
  static constexpr std::uint32_t kIdle = 0;
  static constexpr std::uint32_t kNotified = 1;
  static constexpr std::uint32_t kSleeping = 2;
  std::atomic<std::uint32_t> state_{kIdle};
};

}  // namespace explorb::rt
