#pragma once
// Tells a machine stall from a task's own slowness. A VM's host that holds the guest's vCPUs for
// milliseconds (measured on the 2-vCPU CI machines: 8-15 ms every 10-30 s, on both vCPUs at once,
// with no steal time reported) makes the thread that was running look as if it had used that time
// itself: its own CPU time grows with the wall time, so WorkQueue's CPU-time rule cannot excuse it.
//
// The host also holds one vCPU alone (a bare SCHED_FIFO sleep loop wakes late for 3-25 % of its
// releases), and a witness on the other CPU cannot see that. So the witness is one thread per CPU,
// pinned to it, at the highest priority, waking every `period` on the monotonic clock. A wake-up
// later than `threshold` that the guest's scheduler did not cause (the thread's run delay, the time
// it waited runnable, explains less than the lateness) is a stall of that CPU: it did not run. A
// softirq or an interrupt storm on the CPU does not count: the witness waits runnable through it.
// A task's late run (TaskStats::recordLateRun, with the CPU it ended on) that the stalls of its
// CPU overlap by at least its overshoot would have been in time without them: a deadline miss is
// counted preempted, a budget overrun stalled. One that no stall explains within `settle`, or that
// ran on a CPU without a witness, stays its own. A stall is credited from the witness's due time:
// up to one period of a hold that began before it is not (it explains too little, never too much).
//
// This class is the logic, driven by observe() and sweep() (unit tests drive it with made-up
// times); Scheduler owns the threads and their loop (StallWitnessSpec in the deployment table).
#include <array>
#include <atomic>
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

// Summed over the CPUs watched: a stall of the whole machine counts once per CPU.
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
  static constexpr int kMaxCpus = 8;  // CPUs 0..7 can be watched; late runs elsewhere stay their own

  StallWitness(std::span<TaskStats> stats, const StallWitnessSpec& spec) noexcept : stats_(stats), spec_(spec) {}

  // One wake-up of CPU `cpu`'s witness thread (that thread only): it asked to wake at `due`, ran at
  // `woke`, and waited runnable for `runDelay` of the time in between.
  void observe(int cpu, Nanos due, Nanos woke, Nanos runDelay) noexcept;
  // One thread only: looks at every task's waiting late runs, explains those the stalls of their
  // CPU seen so far cover, gives up on those older than `settle`, leaves the rest for the next sweep.
  void sweep(Nanos now) noexcept;

  [[nodiscard]] const StallWitnessSpec& spec() const noexcept { return spec_; }
  // Written by the witness thread, read by anyone (relaxed: counters, not a consistent record).
  [[nodiscard]] StallWitnessCounters counters() const noexcept;

 private:
  // The latest stalls of one CPU, a ring: written by its witness, read by the sweeping one. A window
  // is read while it may be rewritten only after 32 more stalls of that CPU during one sweep.
  struct Window {
    std::atomic<Nanos> begin{0}, end{0};
  };
  struct CpuWindows {
    std::array<Window, kWindows> ring{};
    std::atomic<std::size_t> count{0};
  };
  [[nodiscard]] Nanos stalledWithin(int cpu, Nanos begin, Nanos end) const noexcept;

  std::span<TaskStats> stats_;
  StallWitnessSpec spec_;
  std::array<CpuWindows, kMaxCpus> cpus_{};
  std::atomic<std::uint64_t> wakeups_{0}, stalls_{0}, missesExplained_{0}, overrunsExplained_{0};
  std::atomic<Nanos> longest_{0}, total_{0};
};

}  // namespace explorb::rt
