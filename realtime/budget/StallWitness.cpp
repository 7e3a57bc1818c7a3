#include "realtime/budget/StallWitness.hpp"

#include <algorithm>

namespace explorb::rt {

void StallWitness::observe(int cpu, Nanos due, Nanos woke, Nanos runDelay) noexcept {
  if (cpu < 0 || cpu >= kMaxCpus) return;
  wakeups_.fetch_add(1, std::memory_order_relaxed);
  const Nanos ran = woke - std::max<Nanos>(runDelay, 0);  // when it could have run but for the guest
  const Nanos unexplained = ran - due;
  if (unexplained <= spec_.threshold) return;
  // The CPU did not run from (at the latest) `due` until the witness could run again.
  CpuWindows& c = cpus_[static_cast<std::size_t>(cpu)];
  const std::size_t n = c.count.load(std::memory_order_relaxed);
  Window& w = c.ring[n % kWindows];
  w.begin.store(due, std::memory_order_relaxed);
  w.end.store(ran, std::memory_order_relaxed);
  c.count.store(n + 1, std::memory_order_release);
  stalls_.fetch_add(1, std::memory_order_relaxed);
  total_.fetch_add(unexplained, std::memory_order_relaxed);
  Nanos longest = longest_.load(std::memory_order_relaxed);
  while (unexplained > longest && !longest_.compare_exchange_weak(longest, unexplained, std::memory_order_relaxed)) {
  }
}

Nanos StallWitness::stalledWithin(int cpu, Nanos begin, Nanos end) const noexcept {
  if (cpu < 0 || cpu >= kMaxCpus) return 0;
  const CpuWindows& c = cpus_[static_cast<std::size_t>(cpu)];
  const std::size_t n = std::min(c.count.load(std::memory_order_acquire), kWindows);
  Nanos covered = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Nanos b = c.ring[i].begin.load(std::memory_order_relaxed);
    const Nanos e = c.ring[i].end.load(std::memory_order_relaxed);
    covered += std::max<Nanos>(0, std::min(end, e) - std::max(begin, b));
  }
  return covered;
}

void StallWitness::sweep(Nanos now) noexcept {
  for (TaskStats& s : stats_) {
    LateRun late;
    while (s.peekLateRun(late)) {
      if (stalledWithin(late.cpu, late.begin, late.end) >= late.overshoot) {
        s.explain(late);
        (late.overBudget ? overrunsExplained_ : missesExplained_).fetch_add(1, std::memory_order_relaxed);
      } else if (now - late.end < spec_.settle) {
        break;  // a stall that overlaps it may not have been seen yet
      }
      s.popLateRun();
    }
  }
}

StallWitnessCounters StallWitness::counters() const noexcept {
  return {wakeups_.load(std::memory_order_relaxed),         stalls_.load(std::memory_order_relaxed),
          longest_.load(std::memory_order_relaxed),         total_.load(std::memory_order_relaxed),
          missesExplained_.load(std::memory_order_relaxed), overrunsExplained_.load(std::memory_order_relaxed)};
}

}  // namespace explorb::rt
