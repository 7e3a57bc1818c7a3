#pragma once
// The scheduling logic of one worker, with no thread of its own: a fixed set of tasks in priority
// order, each periodic or data-triggered. dispatch() runs every task that is ready, highest priority
// first (non-preemptive within a queue, like PX4's work queues), records each run in the task's
// TaskStats, and returns the next periodic release so the caller knows when to sleep until.
// Unit tests call dispatch() directly with a SimClock as a fake clock: synchronous, no sleeps.
//
// Overrun policy (periodic tasks): a run that ends after its deadline (release + period) counts a
// deadline miss. A task that starts a whole period or more after its release skips to the latest
// release not after now and counts the releases it skipped; it never runs several times back to
// back to catch up. Start jitter is always measured from the release that was due, so a skip
// shows in the jitter figures too.
#include <array>
#include <atomic>
#include <cstddef>

#include "realtime/budget/TaskStats.hpp"
#include "realtime/sched/Task.hpp"
#include "realtime/sched/WakeEvent.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::rt {

// Called on the worker thread after a run that exceeded its budget, with its execution (wall) time
// and its own CPU time (equal to exec on a fake clock): the difference is time the worker was held
// off its CPU. Must not block.
struct OverrunHook {
  void (*fn)(void* context, const TaskSpec& task, Nanos exec, Nanos cpu) noexcept = nullptr;
  void* context = nullptr;
};

class WorkQueue {
 public:
  static constexpr std::size_t kMaxTasks = 16;

  // `trigger` times releases and data triggers (monotonic, or the simulator's clock); `budget`
  // measures execution time (always the monotonic clock on the robot).
  WorkQueue(const Clock& trigger, const Clock& budget) : trigger_(trigger), budget_(budget) {}
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // Start-up. add() returns the task's slot in this queue, or -1 when the queue is full.
  int add(const TaskSpec& spec, Runnable& body, TaskStats& stats);
  void setOverrunHook(OverrunHook hook) noexcept { hook_ = hook; }
  void setWakeEvent(WakeEvent* event) noexcept { wake_ = event; }
  // First release of every periodic task at t0 (trigger-clock time).
  void start(Nanos t0) noexcept;

  // Running. Runs ready tasks until none is ready or stop was requested; returns the earliest
  // next periodic release (kNever if there is none).
  Nanos dispatch() noexcept;
  // Any thread: marks data task `slot` ready and wakes the worker.
  void notify(int slot) noexcept;
  void requestStop() noexcept;
  [[nodiscard]] bool stopRequested() const noexcept { return stop_.load(std::memory_order_acquire); }

  [[nodiscard]] const Clock& triggerClock() const noexcept { return trigger_; }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }

 private:
  struct Entry {
    const TaskSpec* spec{nullptr};
    Runnable* body{nullptr};
    TaskStats* stats{nullptr};
    Nanos nextRelease{kNever};
    std::atomic<Nanos> pendingSince{kNever};  // data tasks: first notify not yet served
  };
  bool ready(const Entry& e, Nanos now) const noexcept;
  void run(Entry& e, Nanos now) noexcept;

  const Clock& trigger_;
  const Clock& budget_;
  std::array<Entry, kMaxTasks> entries_{};
  std::array<std::size_t, kMaxTasks> order_{};  // entry indices, highest priority first
  std::size_t count_{0};
  OverrunHook hook_{};
  WakeEvent* wake_{nullptr};
  Nanos busyUntil_{0};  // trigger clock: the end of the last run
  std::atomic<bool> stop_{false};
};

}  // namespace explorb::rt
