#include "realtime/time/Clock.hpp"

#include <ctime>

namespace explorb::rt {

Nanos monotonicNow() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Nanos>(ts.tv_sec) * kNanosPerSecond + ts.tv_nsec;
}

Nanos MonotonicClock::now() const noexcept { return monotonicNow(); }

MonotonicClock& MonotonicClock::instance() noexcept {
  static MonotonicClock clock;
  return clock;
}

bool SimClock::advanceTo(Nanos t) noexcept {
  Nanos current = now_.load(std::memory_order_relaxed);
  do {
    if (t < current) return false;
  } while (!now_.compare_exchange_weak(current, t, std::memory_order_acq_rel));
  const std::size_t n = hookCount_.load(std::memory_order_acquire);
  for (std::size_t i = 0; i < n; ++i) hooks_[i].fn(hooks_[i].context);
  return true;
}

bool SimClock::addWakeHook(WakeHook hook, void* context) noexcept {
  const std::size_t n = hookCount_.load(std::memory_order_relaxed);
  if (n == kMaxWakeHooks) return false;
  hooks_[n] = Hook{hook, context};
  hookCount_.store(n + 1, std::memory_order_release);
  return true;
}

}  // namespace explorb::rt
