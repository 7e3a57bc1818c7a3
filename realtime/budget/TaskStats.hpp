#pragma once
// Per-task timing record (PX4's perf counters, F Prime's rate-group slip counters): execution time
// (count, last, mean, p50, p99, max), budget overruns, deadline misses, skipped releases and start
// jitter, all in storage fixed at construction.
//
// Written by exactly one thread (the worker that runs the task); readable by any thread at any time
// without locks. snapshot() uses a sequence counter so the scalar fields it returns belong to the
// same run; the percentiles come from histograms and are within 6.25 % (see Histogram).
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "realtime/budget/Histogram.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::rt {

struct TaskStatsSnapshot {
  std::uint64_t runs{0};
  Nanos lastExec{0};
  Nanos meanExec{0};
  Nanos p50Exec{0};
  Nanos p99Exec{0};
  Nanos maxExec{0};
  std::uint64_t budgetOverruns{0};   // runs whose execution time exceeded the budget
  std::uint64_t deadlineMisses{0};   // periodic runs that ended after their deadline
  std::uint64_t preemptedMisses{0};  // of those, runs whose own CPU time, from when their worker was
                                     // free for them, would have ended in time: the thread was held off
                                     // its CPU or woken late (a higher priority, the OS), or that a
                                     // machine stall made late (StallWitness: a VM's host holding the
                                     // vCPUs, which the guest charges to the running thread's CPU time)
  std::uint64_t overrunsStalled{0};  // budget overruns that machine stalls made (StallWitness): the
                                     // run's time less the stalls in it was inside the budget
  std::uint64_t skippedReleases{0};  // periodic releases dropped by the skip overrun policy
  Nanos lastJitter{0};               // start - due release (periodic) or start - trigger (data)
  Nanos minJitter{0};
  Nanos maxJitter{0};
  Nanos p50AbsJitter{0};
  Nanos p99AbsJitter{0};
  bool consistent{true};  // false if the writer kept racing the reader (fields may mix runs)
};

// A run late in a way its worker cannot explain, for the stall witness (monotonic clock): a deadline
// miss its own CPU time does not explain (from when the worker was free for the run to its end, by
// how much it ended after its deadline), or a budget overrun (the run, by how much it overran).
struct LateRun {
  Nanos begin{0};
  Nanos end{0};
  Nanos overshoot{0};
  bool overBudget{false};  // an overrun; else a deadline miss
  int cpu{-1};             // the CPU it ended on (sched_getcpu), -1 unknown
};

class TaskStats {
 public:
  static constexpr std::size_t kPendingLateRuns = 8;

  // Writer side: one completed run.
  void recordRun(Nanos exec, Nanos jitter, bool overBudget, bool missedDeadline, bool preempted = false) noexcept;
  void recordSkipped(std::uint64_t releases) noexcept;
  // Writer side: a late run for the stall witness to look at (dropped, and stays the task's own,
  // when 8 wait).
  void recordLateRun(const LateRun& run) noexcept;

  // Stall-witness side (one thread): the oldest late run waiting, without taking it; taking it; and
  // counting it the machine's after all (a miss preempted, an overrun stalled).
  [[nodiscard]] bool peekLateRun(LateRun& out) const noexcept;
  void popLateRun() noexcept;
  void explain(const LateRun& run) noexcept {
    std::atomic<std::uint64_t>& n = run.overBudget ? stalledOverruns_ : stalledMisses_;
    n.store(n.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  // Reader side.
  [[nodiscard]] TaskStatsSnapshot snapshot() const noexcept;
  [[nodiscard]] std::uint64_t runs() const noexcept { return runs_.load(std::memory_order_relaxed); }

 private:
  // Sequence lock without fences (ThreadSanitizer does not model them): fields are stored with
  // release, so the odd sequence value is visible before any of them, and loaded with acquire, so
  // the reader's second sequence load cannot move before them. Both are plain moves on x86-64.
  void beginWrite() noexcept;
  void endWrite() noexcept;
  template <typename T>
  static void put(std::atomic<T>& a, T v) noexcept {
    a.store(v, std::memory_order_release);
  }
  template <typename T>
  static void bump(std::atomic<T>& a, T by) noexcept {
    put(a, a.load(std::memory_order_relaxed) + by);
  }
  template <typename T>
  static T get(const std::atomic<T>& a) noexcept {
    return a.load(std::memory_order_acquire);
  }

  std::atomic<std::uint32_t> seq_{0};  // odd while a write is in progress
  std::atomic<std::uint64_t> runs_{0};
  std::atomic<Nanos> lastExec_{0};
  std::atomic<Nanos> sumExec_{0};
  std::atomic<Nanos> maxExec_{0};
  std::atomic<std::uint64_t> budgetOverruns_{0};
  std::atomic<std::uint64_t> deadlineMisses_{0};
  std::atomic<std::uint64_t> preemptedMisses_{0};
  std::atomic<std::uint64_t> skippedReleases_{0};
  std::atomic<std::uint64_t> stalledMisses_{0}, stalledOverruns_{0};  // written by the stall witness only
  // Single-producer (the worker) single-consumer (the witness) ring of late runs.
  std::array<LateRun, kPendingLateRuns> pending_{};
  std::atomic<std::uint32_t> pendingHead_{0}, pendingTail_{0};
  std::atomic<Nanos> lastJitter_{0};
  std::atomic<Nanos> minJitter_{0};
  std::atomic<Nanos> maxJitter_{0};
  Histogram exec_;
  Histogram absJitter_;
};

}  // namespace explorb::rt
