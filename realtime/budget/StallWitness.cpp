#include "realtime/budget/StallWitness.hpp"

#include <algorithm>

namespace explorb::rt {

void StallWitness::observe(Nanos due, Nanos woke, Nanos runDelay) noexcept {
  add(wakeups_, 1);
  const Nanos unexplained = (woke - due) - std::max<Nanos>(runDelay, 0);
  if (unexplained <= spec_.threshold) return;
  // The machine did not run from (at the latest) `due` until the witness could run again.
  windows_[windowCount_++ % kWindows] = {due, woke - std::max<Nanos>(runDelay, 0)};
  const Nanos length = unexplained;
  add(stalls_, 1);
  total_.store(total_.load(std::memory_order_relaxed) + length, std::memory_order_relaxed);
  if (length > longest_.load(std::memory_order_relaxed)) longest_.store(length, std::memory_order_relaxed);
}

Nanos StallWitness::stalledWithin(Nanos begin, Nanos end) const noexcept {
  Nanos covered = 0;
  for (std::size_t i = 0; i < std::min(windowCount_, kWindows); ++i) {
    const Window& w = windows_[i];
    covered += std::max<Nanos>(0, std::min(end, w.end) - std::max(begin, w.begin));
  }
  return covered;
}

void StallWitness::sweep(Nanos now) noexcept {
  for (TaskStats& s : stats_) {
    LateRun late;
    while (s.peekLateRun(late)) {
      if (stalledWithin(late.begin, late.end) >= late.overshoot) {
        s.explain(late);
        add(late.overBudget ? overrunsExplained_ : missesExplained_, 1);
      } else if (now - late.end < spec_.settle) {
        break;  // a stall that overlaps it may not have been seen yet
      }
      s.popLateRun();
    }
  }
}

StallWitnessCounters StallWitness::counters() const noexcept {
  return {wakeups_.load(std::memory_order_relaxed), stalls_.load(std::memory_order_relaxed),
          longest_.load(std::memory_order_relaxed), total_.load(std::memory_order_relaxed),
          missesExplained_.load(std::memory_order_relaxed), overrunsExplained_.load(std::memory_order_relaxed)};
}

}  // namespace explorb::rt
