// The scheduling logic with a fake clock: synchronous and deterministic, no threads, no sleeps.
// The test owns the work queue, moves time, calls dispatch() and asserts on what ran.
#include "realtime/sched/WorkQueue.hpp"

#include <gtest/gtest.h>
#include <time.h>

#include <string>
#include <utility>
#include <vector>

namespace explorb::rt {
namespace {

constexpr Nanos kMs = kNanosPerMilli;

// Records each run; optionally spends fake time inside the run.
class Recorder final : public Runnable {
 public:
  Recorder(std::string name, std::vector<std::string>& log, SimClock* clock = nullptr)
      : name_(std::move(name)), log_(log), clock_(clock) {}
  void run(const TaskContext& ctx) noexcept override {
    log_.push_back(name_);
    contexts.push_back(ctx);
    if (clock_ != nullptr && spend > 0) clock_->advanceBy(std::exchange(spend, 0));
  }
  Nanos spend{0};  // fake time the next run takes (one-shot)
  std::vector<TaskContext> contexts;

 private:
  std::string name_;
  std::vector<std::string>& log_;
  SimClock* clock_;
};

struct Fixture : ::testing::Test {
  SimClock clock{0};
  WorkQueue queue{clock, clock};
  std::vector<std::string> log;
};

using WorkQueueTest = Fixture;

TEST_F(WorkQueueTest, PeriodicReleasesAtAbsoluteDeadlines) {
  const TaskSpec spec{"p", "wq", Trigger::Periodic, 10 * kMs, 0, 0};
  TaskStats stats;
  Recorder body("p", log);
  ASSERT_EQ(queue.add(spec, body, stats), 0);
  queue.start(0);

  EXPECT_EQ(queue.dispatch(), 10 * kMs) << "runs the release at t0 and reports the next one";
  EXPECT_EQ(log.size(), 1u);
  clock.advanceTo(7 * kMs);
  EXPECT_EQ(queue.dispatch(), 10 * kMs);
  EXPECT_EQ(log.size(), 1u) << "not due before its release";
  clock.advanceTo(13 * kMs);  // 3 ms late
  EXPECT_EQ(queue.dispatch(), 20 * kMs) << "the next release stays on the grid, not now + period";
  ASSERT_EQ(body.contexts.size(), 2u);
  EXPECT_EQ(body.contexts[1].release, 10 * kMs);
  EXPECT_EQ(body.contexts[1].now, 13 * kMs);
  const TaskStatsSnapshot snap = stats.snapshot();
  EXPECT_EQ(snap.runs, 2u);
  EXPECT_EQ(snap.maxJitter, 3 * kMs);
  EXPECT_EQ(snap.deadlineMisses, 0u);
}

TEST_F(WorkQueueTest, HigherPriorityRunsFirstWhenBothAreReady) {
  const TaskSpec low{"low", "wq", Trigger::Periodic, 10 * kMs, 0, 1};
  const TaskSpec high{"high", "wq", Trigger::Periodic, 10 * kMs, 0, 5};
  const TaskSpec data{"data", "wq", Trigger::Data, 0, 0, 3};
  TaskStats s1, s2, s3;
  Recorder a("low", log), b("high", log), c("data", log);
  queue.add(low, a, s1);
  queue.add(high, b, s2);
  const int dataSlot = queue.add(data, c, s3);
  queue.start(0);
  queue.notify(dataSlot);
  queue.dispatch();
  EXPECT_EQ(log, (std::vector<std::string>{"high", "data", "low"}));
}

TEST_F(WorkQueueTest, DataTaskRunsOncePerBurstOfNotifies) {
  const TaskSpec spec{"d", "wq", Trigger::Data, 0, 0, 0};
  TaskStats stats;
  Recorder body("d", log);
  const int slot = queue.add(spec, body, stats);
  queue.start(0);
  EXPECT_EQ(queue.dispatch(), kNever) << "a data task alone never needs a timed wake-up";
  EXPECT_TRUE(log.empty());
  clock.advanceTo(1 * kMs);
  queue.notify(slot);
  clock.advanceTo(2 * kMs);
  queue.notify(slot);  // the task drains its queue, so one run serves both
  clock.advanceTo(4 * kMs);
  queue.dispatch();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(body.contexts[0].release, 1 * kMs) << "the first unserved notify is the release";
  EXPECT_EQ(stats.snapshot().lastJitter, 3 * kMs) << "trigger-to-start latency";
  queue.dispatch();
  EXPECT_EQ(log.size(), 1u);
}

TEST_F(WorkQueueTest, OverrunCountsAMissAndSkipsToTheGridWithoutCatchingUp) {
  const TaskSpec spec{"p", "wq", Trigger::Periodic, 10 * kMs, 0, 0};
  TaskStats stats;
  Recorder body("p", log, &clock);
  queue.add(spec, body, stats);
  queue.start(0);
  body.spend = 25 * kMs;  // release 0 ends at 25 ms, past its 10 ms deadline
  queue.dispatch();
  // dispatch() goes on at 25 ms: release 10 is skipped, release 20 runs at once (5 ms late).
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(body.contexts[1].release, 20 * kMs);
  const TaskStatsSnapshot snap = stats.snapshot();
  EXPECT_EQ(snap.deadlineMisses, 1u);
  EXPECT_EQ(snap.skippedReleases, 1u);
  EXPECT_EQ(snap.runs, 2u) << "one late run, not a burst of catch-up runs";
  EXPECT_EQ(snap.lastJitter, 15 * kMs) << "jitter counts from the release that was due (10 ms)";
}

TEST_F(WorkQueueTest, BudgetOverrunIsCountedAndReportedThroughTheHook) {
  const TaskSpec spec{"slow", "wq", Trigger::Periodic, 100 * kMs, 2 * kMs, 0};
  TaskStats stats;
  Recorder body("slow", log, &clock);
  queue.add(spec, body, stats);
  struct Seen {
    const TaskSpec* task{nullptr};
    Nanos exec{0}, cpu{0};
    int calls{0};
  } seen;
  queue.setOverrunHook({[](void* ctx, const TaskSpec& t, Nanos exec, Nanos cpu) noexcept {
                          auto& s = *static_cast<Seen*>(ctx);
                          s.task = &t;
                          s.exec = exec;
                          s.cpu = cpu;
                          ++s.calls;
                        },
                        &seen});
  queue.start(0);
  body.spend = 1 * kMs;
  queue.dispatch();
  EXPECT_EQ(seen.calls, 0) << "within budget";
  clock.advanceTo(100 * kMs);
  body.spend = 3 * kMs;
  queue.dispatch();
  EXPECT_EQ(seen.calls, 1);
  EXPECT_EQ(seen.task, &spec);
  EXPECT_EQ(seen.exec, 3 * kMs);
  EXPECT_EQ(seen.cpu, 3 * kMs) << "on a fake clock the CPU time is the execution time";
  const TaskStatsSnapshot snap = stats.snapshot();
  EXPECT_EQ(snap.budgetOverruns, 1u);
  EXPECT_EQ(snap.deadlineMisses, 0u) << "over budget is not the same as past the deadline";
  EXPECT_EQ(snap.maxExec, 3 * kMs);
  EXPECT_EQ(snap.meanExec, 2 * kMs);
}

TEST_F(WorkQueueTest, BudgetUsesItsOwnClock) {
  SimClock budgetClock{0};
  WorkQueue q(clock, budgetClock);
  const TaskSpec spec{"p", "wq", Trigger::Periodic, 10 * kMs, 1 * kMs, 0};
  TaskStats stats;
  Recorder body("p", log, &budgetClock);
  body.spend = 5 * kMs;  // CPU-wall time passes, simulated time does not
  q.add(spec, body, stats);
  q.start(0);
  q.dispatch();
  const TaskStatsSnapshot snap = stats.snapshot();
  EXPECT_EQ(snap.budgetOverruns, 1u);
  EXPECT_EQ(snap.deadlineMisses, 0u);
}

TEST_F(WorkQueueTest, StopEndsDispatchWithoutRunning) {
  const TaskSpec spec{"p", "wq", Trigger::Periodic, 10 * kMs, 0, 0};
  TaskStats stats;
  Recorder body("p", log);
  queue.add(spec, body, stats);
  queue.start(0);
  queue.requestStop();
  queue.dispatch();
  EXPECT_TRUE(log.empty());
  EXPECT_TRUE(queue.stopRequested());
}

TEST_F(WorkQueueTest, FullQueueRefusesMoreTasks) {
  std::vector<TaskSpec> specs(WorkQueue::kMaxTasks + 1, TaskSpec{"t", "wq", Trigger::Data, 0, 0, 0});
  std::vector<TaskStats> stats(specs.size());
  Recorder body("t", log);
  for (std::size_t i = 0; i < WorkQueue::kMaxTasks; ++i)
    EXPECT_EQ(queue.add(specs[i], body, stats[i]), static_cast<int>(i));
  EXPECT_EQ(queue.add(specs.back(), body, stats.back()), -1);
}

// On the real clock: a run that ends after its deadline while its own CPU time was tiny (here it
// sleeps, as a thread the host deschedules) is a miss counted as preempted; one that spends its
// period computing is a miss of its own.
class Sleeper final : public Runnable {
 public:
  void run(const TaskContext&) noexcept override {
    if (!longRun) return;
    longRun = false;  // one long run; the release it made due runs short
    if (sleep) {
      const timespec ts{0, 15'000'000};
      nanosleep(&ts, nullptr);
    } else {
      const Nanos until = monotonicNow() + 15 * kMs;
      while (monotonicNow() < until) {
      }
    }
  }
  bool sleep{true};
  bool longRun{true};
};

TEST(WorkQueueRealClock, AMissWhileTheThreadWasOffItsCpuIsCountedAsPreempted) {
  MonotonicClock& clock = MonotonicClock::instance();
  WorkQueue queue{clock, clock};
  const TaskSpec spec{"p", "wq", Trigger::Periodic, 10 * kMs, 0, 0};
  TaskStats stats;
  Sleeper body;
  ASSERT_EQ(queue.add(spec, body, stats), 0);
  queue.start(clock.now());
  (void)queue.dispatch();  // sleeps 15 ms of a 10 ms period
  TaskStatsSnapshot snap = stats.snapshot();
  EXPECT_EQ(snap.deadlineMisses, 1u);
  EXPECT_EQ(snap.preemptedMisses, 1u);
  body.sleep = false;  // computes 15 ms
  body.longRun = true;
  queue.start(clock.now());
  (void)queue.dispatch();
  snap = stats.snapshot();
  EXPECT_EQ(snap.deadlineMisses, 2u);
  EXPECT_EQ(snap.preemptedMisses, 1u) << "a run that computed past its deadline missed it itself";
  // Only that miss waits for the stall witness: from its release to its end, about 5 ms late.
  LateRun miss;
  ASSERT_TRUE(stats.peekLateRun(miss));
  EXPECT_GE(miss.end - miss.begin, 15 * kMs);
  EXPECT_GE(miss.overshoot, 5 * kMs);
  EXPECT_LT(miss.overshoot, miss.end - miss.begin);
  EXPECT_GE(miss.cpu, 0) << "the CPU it ended on, for that CPU's witness";
  stats.popLateRun();
  EXPECT_FALSE(stats.peekLateRun(miss));
}

// Computes `ms` of its thread's CPU time on every run (not of wall time: on a loaded machine the
// run is descheduled meanwhile, and the rule under test counts the CPU time).
struct Computer : Runnable {
  explicit Computer(Nanos ms) : ms_(ms) {}
  static Nanos cpuNow() noexcept {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<Nanos>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
  }
  void run(const TaskContext&) noexcept override {
    const Nanos until = cpuNow() + ms_ * kMs;
    while (cpuNow() < until) {
    }
  }
  Nanos ms_;
};

// Each case is tried until one try has exactly the one miss it sets up: on a loaded machine a run
// can be held off so long that the next release is missed too, and then the try says nothing.
template <typename Case>
TaskStatsSnapshot firstCleanTry(Case once) {
  TaskStatsSnapshot snap{};
  for (int attempt = 0; attempt < 10; ++attempt) {
    snap = once();
    if (snap.deadlineMisses == 1) break;
  }
  return snap;
}

TEST(WorkQueueRealClock, AnIdleWorkerWokenLateWasHeldOffButWaitingBehindItsOwnTaskWasNot) {
  MonotonicClock& clock = MonotonicClock::instance();
  const TaskSpec spec{"b", "wq", Trigger::Periodic, 20 * kMs, 0, 0};
  Computer body(12);
  // Released at t0, the worker idle but woken 12 ms late: ends at about 24 ms of a 20 ms period.
  const TaskStatsSnapshot late = firstCleanTry([&] {
    WorkQueue queue{clock, clock};
    TaskStats stats;
    EXPECT_EQ(queue.add(spec, body, stats), 0);
    queue.start(clock.now());
    const timespec wake{0, 12'000'000};
    nanosleep(&wake, nullptr);
    (void)queue.dispatch();
    return stats.snapshot();
  });
  ASSERT_EQ(late.deadlineMisses, 1u);
  EXPECT_EQ(late.preemptedMisses, 1u) << "its own 12 ms would have ended in time";
  // Released at t0 behind a higher-priority task of the same worker that computes 12 ms.
  const TaskStatsSnapshot behind = firstCleanTry([&] {
    WorkQueue queue{clock, clock};
    const TaskSpec first{"a", "wq", Trigger::Periodic, 1000 * kMs, 0, 10};
    Computer ahead(12);
    TaskStats statsA, statsB;
    EXPECT_EQ(queue.add(first, ahead, statsA), 0);
    EXPECT_EQ(queue.add(spec, body, statsB), 1);
    queue.start(clock.now());
    (void)queue.dispatch();
    return statsB.snapshot();
  });
  ASSERT_EQ(behind.deadlineMisses, 1u);
  EXPECT_EQ(behind.preemptedMisses, 0u) << "the table put it behind 12 ms of its own worker's work";
}

}  // namespace
}  // namespace explorb::rt
