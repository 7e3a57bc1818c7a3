#include "realtime/budget/TaskStats.hpp"

#include <algorithm>

namespace explorb::rt {

void TaskStats::beginWrite() noexcept {
  seq_.store(seq_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

void TaskStats::endWrite() noexcept { seq_.store(seq_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

void TaskStats::recordRun(Nanos exec, Nanos jitter, bool overBudget, bool missedDeadline, bool preempted) noexcept {
  beginWrite();
  const std::uint64_t n = runs_.load(std::memory_order_relaxed);
  put(runs_, n + 1);
  put(lastExec_, exec);
  bump(sumExec_, exec);
  if (exec > maxExec_.load(std::memory_order_relaxed)) put(maxExec_, exec);
  if (overBudget) bump(budgetOverruns_, std::uint64_t{1});
  if (missedDeadline) bump(deadlineMisses_, std::uint64_t{1});
  if (missedDeadline && preempted) bump(preemptedMisses_, std::uint64_t{1});
  put(lastJitter_, jitter);
  if (n == 0 || jitter < minJitter_.load(std::memory_order_relaxed)) put(minJitter_, jitter);
  if (n == 0 || jitter > maxJitter_.load(std::memory_order_relaxed)) put(maxJitter_, jitter);
  endWrite();
  exec_.record(exec);
  absJitter_.record(jitter < 0 ? -jitter : jitter);
}

void TaskStats::recordSkipped(std::uint64_t releases) noexcept {
  beginWrite();
  bump(skippedReleases_, releases);
  endWrite();
}

void TaskStats::recordLateRun(const LateRun& run) noexcept {
  const std::uint32_t tail = pendingTail_.load(std::memory_order_relaxed);
  if (tail - pendingHead_.load(std::memory_order_acquire) == kPendingLateRuns) return;
  pending_[tail % kPendingLateRuns] = run;
  pendingTail_.store(tail + 1, std::memory_order_release);
}

bool TaskStats::peekLateRun(LateRun& out) const noexcept {
  const std::uint32_t head = pendingHead_.load(std::memory_order_relaxed);
  if (head == pendingTail_.load(std::memory_order_acquire)) return false;
  out = pending_[head % kPendingLateRuns];
  return true;
}

void TaskStats::popLateRun() noexcept {
  pendingHead_.store(pendingHead_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

TaskStatsSnapshot TaskStats::snapshot() const noexcept {
  TaskStatsSnapshot out;
  out.consistent = false;
  // A write takes well under a microsecond; a reader that keeps losing the race keeps the last
  // (possibly mixed, flagged inconsistent) read rather than spin without bound.
  for (int attempt = 0; attempt < 64 && !out.consistent; ++attempt) {
    const std::uint32_t before = seq_.load(std::memory_order_acquire);
    out.runs = get(runs_);
    out.lastExec = get(lastExec_);
    const Nanos sum = get(sumExec_);
    out.maxExec = get(maxExec_);
    out.budgetOverruns = get(budgetOverruns_);
    out.deadlineMisses = get(deadlineMisses_);
    out.preemptedMisses = get(preemptedMisses_) + get(stalledMisses_);
    out.overrunsStalled = get(stalledOverruns_);
    out.skippedReleases = get(skippedReleases_);
    out.lastJitter = get(lastJitter_);
    out.minJitter = get(minJitter_);
    out.maxJitter = get(maxJitter_);
    out.meanExec = out.runs == 0 ? 0 : sum / static_cast<Nanos>(out.runs);
    out.consistent = (before & 1U) == 0 && seq_.load(std::memory_order_relaxed) == before;
  }
  // Percentiles never exceed the exact maximum (a bucket's middle can).
  out.p50Exec = std::min(exec_.quantile(0.50), out.maxExec);
  out.p99Exec = std::min(exec_.quantile(0.99), out.maxExec);
  const Nanos maxAbs = std::max(out.maxJitter, -out.minJitter);
  out.p50AbsJitter = std::min(absJitter_.quantile(0.50), maxAbs);
  out.p99AbsJitter = std::min(absJitter_.quantile(0.99), maxAbs);
  return out;
}

}  // namespace explorb::rt
