#include "realtime/budget/TaskStats.hpp"

#include <algorithm>

namespace explorb::rt {

void TaskStats::recordRun(Nanos exec, Nanos jitter, bool overBudget, bool missedDeadline) noexcept {
  const std::uint32_t s = seq_.load(std::memory_order_relaxed);
  seq_.store(s + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);

  const std::uint64_t n = runs_.load(std::memory_order_relaxed);
  runs_.store(n + 1, std::memory_order_relaxed);
  lastExec_.store(exec, std::memory_order_relaxed);
  bump(sumExec_, exec);
  if (exec > maxExec_.load(std::memory_order_relaxed)) maxExec_.store(exec, std::memory_order_relaxed);
  if (overBudget) bump(budgetOverruns_, std::uint64_t{1});
  if (missedDeadline) bump(deadlineMisses_, std::uint64_t{1});
  lastJitter_.store(jitter, std::memory_order_relaxed);
  if (n == 0 || jitter < minJitter_.load(std::memory_order_relaxed)) {
    minJitter_.store(jitter, std::memory_order_relaxed);
  }
  if (n == 0 || jitter > maxJitter_.load(std::memory_order_relaxed)) {
    maxJitter_.store(jitter, std::memory_order_relaxed);
  }
  exec_.record(exec);
  absJitter_.record(jitter < 0 ? -jitter : jitter);

  seq_.store(s + 2, std::memory_order_release);
}

void TaskStats::recordSkipped(std::uint64_t releases) noexcept {
  const std::uint32_t s = seq_.load(std::memory_order_relaxed);
  seq_.store(s + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  bump(skippedReleases_, releases);
  seq_.store(s + 2, std::memory_order_release);
}

TaskStatsSnapshot TaskStats::snapshot() const noexcept {
  TaskStatsSnapshot out;
  out.consistent = false;
  // A write takes well under a microsecond; a reader that keeps losing the race keeps the last
  // (possibly mixed, flagged inconsistent) read rather than spin without bound.
  for (int attempt = 0; attempt < 64; ++attempt) {
    const std::uint32_t before = seq_.load(std::memory_order_acquire);
    out.runs = runs_.load(std::memory_order_relaxed);
    out.lastExec = lastExec_.load(std::memory_order_relaxed);
    const Nanos sum = sumExec_.load(std::memory_order_relaxed);
    out.maxExec = maxExec_.load(std::memory_order_relaxed);
    out.budgetOverruns = budgetOverruns_.load(std::memory_order_relaxed);
    out.deadlineMisses = deadlineMisses_.load(std::memory_order_relaxed);
    out.skippedReleases = skippedReleases_.load(std::memory_order_relaxed);
    out.lastJitter = lastJitter_.load(std::memory_order_relaxed);
    out.minJitter = minJitter_.load(std::memory_order_relaxed);
    out.maxJitter = maxJitter_.load(std::memory_order_relaxed);
    out.meanExec = out.runs == 0 ? 0 : sum / static_cast<Nanos>(out.runs);
    std::atomic_thread_fence(std::memory_order_acquire);
    if ((before & 1U) == 0 && seq_.load(std::memory_order_relaxed) == before) {
      out.consistent = true;
      break;
    }
  }
  // Percentiles never exceed the exact maximum (a bucket's middle can).
  out.p50Exec = std::min(exec_.quantile(0.50), out.maxExec);
  out.p99Exec = std::min(exec_.quantile(0.99), out.maxExec);
  const Nanos maxAbs = std::max(out.maxJitter, -out.minJitter);
  out.p99AbsJitter = std::min(absJitter_.quantile(0.99), maxAbs);
  return out;
}

}  // namespace explorb::rt
