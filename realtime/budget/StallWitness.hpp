#pragma once
// Tells a machine stall from a task's own slowness. A VM's host that holds the guest's vCPUs for
// milliseconds (measured on the 2-vCPU CI machines: 8-15 ms every 10-30 s, on both vCPUs at once,
// with no steal time reported) makes the thread that was running look as if it had used that time
// itself: its own CPU time grows with the wall time, so WorkQueue's CPU-time rule cannot excuse it.
//
// The witness is a thread of its own at the highest priority that wakes every `period` on the
// monotonic clock. A wake-up later than `threshold` that the guest's scheduler did not cause (the
// thread's run delay, the time it waited runnable, explains less than the lateness) is a stall:
// the machine did not run. A task's late run (TaskStats::recordLateRun) that such stalls overlap by
// at least its overshoot would have been in time without them: a deadline miss is counted
// preempted, a budget overrun stalled. One that no stall explains within `settle` stays its own.
//
// This class is the logic, driven by observe() and sweep() (unit tests drive it with made-up
// times); Scheduler owns the thread and its loop (StallWitnessSpec in the deployment table).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "realtime/budget/TaskStats.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::rt {

struct StallWitnessSpec {
  int priority{99};                    // SCHED_FIFO, above every worker
  Nanos period{2 * kNanosPerMilli};    // wake-up period: stalls longer than period + threshold are seen
  Nanos threshold{kNanosPerMilli};     // lateness not explained by run delay that counts as a stall
  Nanos settle{200 * kNanosPerMilli};  // how long a late run waits for a stall to explain it
};

struct StallWitnessCounters {
  std::uint64_t wakeups{0};
  std::uint64_t stalls{0};
  Nanos longestStall{0};
  Nanos stalledTotal{0};
  std::uint64_t missesExplained{0};
  std::uint64_t overrunsExplained{0};
};

class StallWitness {
 public:
  static constexpr std::size_t kWindows = 32;

  StallWitness(std::span<TaskStats> stats, const StallWitnessSpec& spec) noexcept : stats_(stats), spec_(spec) {}

  // One wake-up of the witness thread: it asked to wake at `due`, ran at `woke`, and waited
  // runnable for `runDelay` of the time in between.
  void observe(Nanos due, Nanos woke, Nanos runDelay) noexcept;
  // Looks at every task's waiting late runs: explains those the stalls seen so far cover, gives up on
  // those older than `settle`, leaves the rest for the next sweep.
  void sweep(Nanos now) noexcept;

  [[nodiscard]] const StallWitnessSpec& spec() const noexcept { return spec_; }
  // Written by the witness thread, read by anyone (relaxed: counters, not a consistent record).
  [[nodiscard]] StallWitnessCounters counters() const noexcept;

 private:
  struct Window {
    Nanos begin{0}, end{0};
  };
  [[nodiscard]] Nanos stalledWithin(Nanos begin, Nanos end) const noexcept;
  static void add(std::atomic<std::uint64_t>& a, std::uint64_t by) noexcept {
    a.store(a.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
  }

  std::span<TaskStats> stats_;
  StallWitnessSpec spec_;
  std::array<Window, kWindows> windows_{};  // the latest stalls, a ring (witness thread only)
  std::size_t windowCount_{0};
  std::atomic<std::uint64_t> wakeups_{0}, stalls_{0}, missesExplained_{0}, overrunsExplained_{0};
  std::atomic<Nanos> longest_{0}, total_{0};
};

}  // namespace explorb::rt
