#include "realtime/sched/WakeEvent.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>

#include "realtime/time/Clock.hpp"

namespace explorb::rt {
namespace {

long futex(std::atomic<std::uint32_t>* word, int op, std::uint32_t value, const timespec* timeout) {
  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), op | FUTEX_PRIVATE_FLAG, value, timeout, nullptr,
                 FUTEX_BITSET_MATCH_ANY);
}

}  // namespace

void WakeEvent::notify() noexcept {
  if (state_.exchange(kNotified, std::memory_order_acq_rel) == kSleeping) {
    futex(&state_, FUTEX_WAKE_BITSET, 1, nullptr);
  }
}

bool WakeEvent::waitUntil(Nanos deadline) noexcept {
  for (;;) {
    std::uint32_t expected = kIdle;
    if (!state_.compare_exchange_strong(expected, kSleeping, std::memory_order_acq_rel)) {
      // Already notified: consume it.
      state_.store(kIdle, std::memory_order_release);
      return true;
    }
    if (deadline != kNever && monotonicNow() >= deadline) {
      expected = kSleeping;
      if (state_.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) return false;
      state_.store(kIdle, std::memory_order_release);
      return true;
    }
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline / kNanosPerSecond);
    ts.tv_nsec = static_cast<long>(deadline % kNanosPerSecond);
    // FUTEX_WAIT_BITSET takes an absolute CLOCK_MONOTONIC time (no FUTEX_CLOCK_REALTIME).
    const long rc = futex(&state_, FUTEX_WAIT_BITSET, kSleeping, deadline == kNever ? nullptr : &ts);
    const int err = rc == 0 ? 0 : errno;
    expected = kSleeping;
    if (state_.compare_exchange_strong(expected, kIdle, std::memory_order_acq_rel)) {
      if (err == ETIMEDOUT) return false;
      continue;  // spurious wake-up or EINTR: sleep again
    }
    state_.store(kIdle, std::memory_order_release);  // notified
    return true;
  }
}

}  // namespace explorb::rt
