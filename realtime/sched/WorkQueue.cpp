#include "realtime/sched/WorkQueue.hpp"

#include <sched.h>
#include <time.h>

#include <algorithm>

namespace explorb::rt {

int WorkQueue::add(const TaskSpec& spec, Runnable& body, TaskStats& stats) {
  if (count_ == kMaxTasks) return -1;
  const std::size_t slot = count_++;
  Entry& e = entries_[slot];
  e.spec = &spec;
  e.body = &body;
  e.stats = &stats;
  // Keep order_ sorted by priority, highest first; equal priorities keep declaration order.
  std::size_t pos = slot;
  while (pos > 0 && entries_[order_[pos - 1]].spec->priority < spec.priority) {
    order_[pos] = order_[pos - 1];
    --pos;
  }
  order_[pos] = slot;
  return static_cast<int>(slot);
}

void WorkQueue::start(Nanos t0) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    Entry& e = entries_[i];
    e.nextRelease = e.spec->trigger == Trigger::Periodic ? t0 : kNever;
  }
}

bool WorkQueue::ready(const Entry& e, Nanos now) const noexcept {
  if (e.spec->trigger == Trigger::Data) {
    return e.pendingSince.load(std::memory_order_acquire) != kNever;
  }
  return e.nextRelease <= now;
}

Nanos WorkQueue::dispatch() noexcept {
  while (!stopRequested()) {
    const Nanos now = trigger_.now();
    Entry* next = nullptr;
    for (std::size_t i = 0; i < count_ && next == nullptr; ++i) {
      Entry& e = entries_[order_[i]];
      if (ready(e, now)) next = &e;
    }
    if (next == nullptr) break;
    run(*next, now);
  }
  Nanos earliest = kNever;
  for (std::size_t i = 0; i < count_; ++i) earliest = std::min(earliest, entries_[i].nextRelease);
  return earliest;
}

namespace {

// The calling thread's CPU time (a syscall that does not block; no vDSO for thread clocks).
Nanos threadCpuNow() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<Nanos>(ts.tv_sec) * kNanosPerSecond + ts.tv_nsec;
}

}  // namespace

void WorkQueue::run(Entry& e, Nanos now) noexcept {
  const TaskSpec& spec = *e.spec;
  Nanos release = 0;
  Nanos lateness = 0;  // start - the release that was due (before any skip): the true wake-up delay
  if (spec.trigger == Trigger::Periodic) {
    release = e.nextRelease;
    lateness = now - release;
    if (now - release >= spec.period) {  // started a period or more late: skip, never catch up
      const Nanos skipped = (now - release) / spec.period;
      release += skipped * spec.period;
      e.stats->recordSkipped(static_cast<std::uint64_t>(skipped));
    }
    e.nextRelease = release + spec.period;
  } else {
    release = e.pendingSince.exchange(kNever, std::memory_order_acq_rel);
    lateness = now - release;
  }

  // On the real clock the run's own CPU time too: a run that missed its deadline though its CPU
  // time would have ended in time was held off the CPU, not slow (on a fake clock they are one).
  const bool realClock = budget_.isMonotonic();
  const Nanos cpuBegin = realClock ? threadCpuNow() : 0;
  const Nanos begin = budget_.now();
  e.body->run(TaskContext{now, release});
  const Nanos exec = budget_.now() - begin;
  const Nanos cpu = realClock ? threadCpuNow() - cpuBegin : exec;

  const bool overBudget = spec.budget > 0 && exec > spec.budget;
  const Nanos end = trigger_.now();
  const bool missed = spec.trigger == Trigger::Periodic && end > release + spec.period;
  // Held off the CPU: from when the worker was free for it (its release, or the end of the run
  // before it on this worker) its own CPU time would have ended in time. A late wake-up of an
  // idle worker is the OS's; waiting behind another task of the same worker is the table's.
  const Nanos free = std::max(release, busyUntil_);
  const bool preempted = missed && (free - release) + cpu <= spec.period;
  busyUntil_ = end;
  e.stats->recordRun(exec, lateness, overBudget, missed, preempted);
  // Left for the stall witness, which may see that the machine itself stood still (monotonic only).
  // The CPU it ended on: the stalls of that CPU may explain it (a pinned worker never leaves it).
  const bool lateForTheWitness = missed && !preempted && realClock && trigger_.isMonotonic();
  const int onCpu = (lateForTheWitness || (overBudget && realClock)) ? sched_getcpu() : -1;
  if (lateForTheWitness) e.stats->recordLateRun({free, end, end - (release + spec.period), false, onCpu});
  if (overBudget && realClock) e.stats->recordLateRun({begin, begin + exec, exec - spec.budget, true, onCpu});
  if (overBudget && hook_.fn != nullptr) hook_.fn(hook_.context, spec, exec, cpu);
}

void WorkQueue::notify(int slot) noexcept {
  Entry& e = entries_[static_cast<std::size_t>(slot)];
  Nanos expected = kNever;
  // Keep the time of the first unserved notify (for the trigger-to-start latency).
  e.pendingSince.compare_exchange_strong(expected, trigger_.now(), std::memory_order_acq_rel);
  if (wake_ != nullptr) wake_->notify();
}

void WorkQueue::requestStop() noexcept {
  stop_.store(true, std::memory_order_release);
  if (wake_ != nullptr) wake_->notify();
}

}  // namespace explorb::rt
