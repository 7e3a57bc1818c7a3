// The scheduler with real threads: table validation, start-up, data triggers, the simulation
// clock, and no heap allocation on the workers after start-up.
#include "realtime/sched/Scheduler.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <thread>
#include <vector>

#include "realtime/queues/SpscQueue.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::rt {
namespace {

constexpr Nanos kMs = kNanosPerMilli;

class CountingTask final : public Runnable {
 public:
  void run(const TaskContext&) noexcept override { runs.fetch_add(1); }
  std::atomic<int> runs{0};
};

// Drains an SPSC queue of integers when triggered.
class Drain final : public Runnable {
 public:
  explicit Drain(SpscQueue<int>& q) : q_(q) {}
  void run(const TaskContext&) noexcept override {
    while (int* v = q_.front()) {
      sum.fetch_add(*v);
      q_.pop();
    }
  }
  std::atomic<long> sum{0};

 private:
  SpscQueue<int>& q_;
};

constexpr WorkerSpec kOneWorker[] = {{"wq:test", 0, -1, 256 * 1024}};

TEST(Scheduler, ReportsEveryTableError) {
  constexpr WorkerSpec workers[] = {{"wq:a", 0, -1, 256 * 1024}, {"wq:a", 120, -1, 256 * 1024}};
  constexpr TaskSpec tasks[] = {
      {"t", "wq:a", Trigger::Periodic, 0, 0, 0},          // no period
      {"t", "wq:nowhere", Trigger::Periodic, kMs, 0, 0},  // duplicate, unknown worker
      {"d", "wq:a", Trigger::Data, kMs, 0, 0},            // data with a period
  };
  Scheduler s(workers, tasks);
  const auto& errors = s.tableErrors();
  auto mentions = [&](const std::string& text) {
    for (const auto& e : errors) {
      if (e.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(mentions("worker 'wq:a' is declared twice"));
  EXPECT_TRUE(mentions("priority 120 is outside 0..99"));
  EXPECT_TRUE(mentions("periodic task 't' needs a period > 0"));
  EXPECT_TRUE(mentions("task 't' is declared twice"));
  EXPECT_TRUE(mentions("worker 'wq:nowhere', which the table does not declare"));
  EXPECT_TRUE(mentions("data-triggered task 'd' must have period 0"));
  EXPECT_FALSE(s.start().empty()) << "a bad table never starts";
}

TEST(Scheduler, RefusesToStartWithAnUnboundTask) {
  constexpr TaskSpec tasks[] = {{"lonely", "wq:test", Trigger::Periodic, 10 * kMs, 0, 0}};
  Scheduler s(kOneWorker, tasks);
  EXPECT_TRUE(s.tableErrors().empty());
  EXPECT_EQ(s.start(), "task 'lonely' has no body bound");
  CountingTask t;
  EXPECT_FALSE(s.bind("no-such-task", t));
}

TEST(Scheduler, RunsPeriodicAndDataTasksOnWorkerThreads) {
  constexpr TaskSpec tasks[] = {
      {"tick", "wq:test", Trigger::Periodic, 5 * kMs, 0, 1},
      {"drain", "wq:test", Trigger::Data, 0, 0, 0},
  };
  Scheduler s(kOneWorker, tasks);
  SpscQueue<int> q(1024);
  CountingTask tick;
  Drain drain(q);
  ASSERT_TRUE(s.bind("tick", tick));
  ASSERT_TRUE(s.bind("drain", drain));
  const TaskNotifier notify = s.notifier("drain");
  ASSERT_TRUE(notify.valid());
  EXPECT_FALSE(s.notifier("tick").valid()) << "only data-triggered tasks take notifications";
  ASSERT_EQ(s.start(), "");
  EXPECT_NE(s.workerThreadId(0), 0);
  long pushed = 0;
  for (int i = 1; i <= 500; ++i) {
    while (!q.try_push(i)) std::this_thread::yield();
    pushed += i;
    notify.notify();
    if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const Nanos deadline = monotonicNow() + 5 * kNanosPerSecond;
  while (drain.sum.load() != pushed && monotonicNow() < deadline) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  s.stop();
  EXPECT_EQ(drain.sum.load(), pushed) << "every item was consumed after its notify";
  EXPECT_GE(tick.runs.load(), 5) << "a 5 ms task over > 60 ms";
  EXPECT_EQ(s.stats(0).runs(), static_cast<std::uint64_t>(tick.runs.load()));
  ASSERT_EQ(s.workerReports().size(), 1u);
  EXPECT_FALSE(s.workerReports()[0].steps.empty());
}

TEST(Scheduler, FollowsASimulationClock) {
  constexpr TaskSpec tasks[] = {{"sim_tick", "wq:test", Trigger::Periodic, 10 * kMs, 0, 0}};
  SimClock sim(1000 * kMs);
  Scheduler s(kOneWorker, tasks, sim);
  CountingTask tick;
  ASSERT_TRUE(s.bind("sim_tick", tick));
  EXPECT_FALSE(s.enableStallWitness(StallWitnessSpec{})) << "stalls are seen on the monotonic clock only";
  ASSERT_EQ(s.start(), "");
  // Wall time passes but sim time does not: the task stays at its first release.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int before = tick.runs.load();
  EXPECT_LE(before, 1);
  // 100 ms of sim time in 10 steps: 10 more releases, each seen by a woken worker.
  for (int i = 0; i < 10; ++i) {
    sim.advanceBy(10 * kMs);
    const Nanos deadline = monotonicNow() + 2 * kNanosPerSecond;
    while (tick.runs.load() < before + i + 1 && monotonicNow() < deadline) std::this_thread::yield();
  }
  s.stop();
  EXPECT_EQ(tick.runs.load(), before + 10);
}

// After start-up, neither the scheduler nor the tasks allocate on the worker threads, and
// notifying from a producer thread allocates nothing either.
TEST(Scheduler, NoHeapAllocationOnWorkersAfterStartUp) {
  constexpr WorkerSpec workers[] = {{"wq:fast", 0, -1, 256 * 1024}, {"wq:slow", 0, -1, 256 * 1024}};
  constexpr TaskSpec tasks[] = {
      {"fast", "wq:fast", Trigger::Periodic, 1 * kMs, 100 * kMs, 0},
      {"drain", "wq:slow", Trigger::Data, 0, 100 * kMs, 0},
  };
  Scheduler s(workers, tasks);
  SpscQueue<int> q(4096);
  CountingTask fast;
  Drain drain(q);
  ASSERT_TRUE(s.bind("fast", fast));
  ASSERT_TRUE(s.bind("drain", drain));
  const TaskNotifier notify = s.notifier("drain");
  ASSERT_TRUE(s.enableStallWitness(StallWitnessSpec{0, 2 * kMs, kMs, 200 * kMs}));
  ASSERT_EQ(s.start(), "");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // past start-up
  const std::uint64_t before0 = test::allocationsOfThread(s.workerThreadId(0));
  const std::uint64_t before1 = test::allocationsOfThread(s.workerThreadId(1));
  // One witness per CPU this process may use, each pinned to its CPU.
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  const std::size_t cpus = std::min<std::size_t>(static_cast<std::size_t>(CPU_COUNT(&allowed)), StallWitness::kMaxCpus);
  ASSERT_EQ(s.stallWitnessThreads(), cpus);
  std::array<std::uint64_t, StallWitness::kMaxCpus> beforeWitness{};
  for (std::size_t i = 0; i < cpus; ++i) beforeWitness[i] = test::allocationsOfThread(s.stallWitnessThreadId(i));
  const std::uint64_t wakeups = s.stallWitness()->counters().wakeups;
  {
    test::AllocationScope producer;
    for (int i = 0; i < 2000; ++i) {
      if (q.try_push(i)) notify.notify();
      if (i % 100 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_EQ(producer.count(), 0u);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // Read the statistics the way telemetry will, from another thread: no allocation either.
  {
    test::AllocationScope reader;
    EXPECT_GT(s.stats(0).snapshot().runs, 50u);
    EXPECT_GT(s.stats(1).snapshot().runs, 0u);
    EXPECT_EQ(reader.count(), 0u);
  }
  EXPECT_EQ(test::allocationsOfThread(s.workerThreadId(0)), before0);
  EXPECT_EQ(test::allocationsOfThread(s.workerThreadId(1)), before1);
  for (std::size_t i = 0; i < cpus; ++i) {
    EXPECT_EQ(test::allocationsOfThread(s.stallWitnessThreadId(i)), beforeWitness[i]);
  }
  EXPECT_GT(s.stallWitness()->counters().wakeups, wakeups + 20 * cpus) << "each witness wakes every 2 ms";
  const std::vector<Scheduler::WorkerReport> reports = s.workerReports();
  ASSERT_EQ(reports.size(), 2 + cpus);
  EXPECT_EQ(reports[2].worker, "stall_witness:0");
  for (std::size_t i = 2; i < reports.size(); ++i) {
    bool pinned = false;
    for (const StepResult& step : reports[i].steps)
      pinned = pinned || (step.step.rfind("affinity cpu", 0) == 0 && step.ok);
    EXPECT_TRUE(pinned) << reports[i].worker << " is pinned to its CPU";
  }
  s.stop();
}

// The control for the test above: a task that allocates is seen by the counter.
TEST(Scheduler, AllocationCounterSeesAWorkerThatAllocates) {
  class Allocating final : public Runnable {
   public:
    void run(const TaskContext&) noexcept override {
      auto* p = new (std::nothrow) int(1);
      delete p;
      runs.fetch_add(1);
    }
    std::atomic<int> runs{0};
  };
  constexpr TaskSpec tasks[] = {{"alloc", "wq:test", Trigger::Periodic, 1 * kMs, 0, 0}};
  Scheduler s(kOneWorker, tasks);
  Allocating body;
  ASSERT_TRUE(s.bind("alloc", body));
  ASSERT_EQ(s.start(), "");
  while (body.runs.load() < 3) std::this_thread::yield();
  const std::uint64_t before = test::allocationsOfThread(s.workerThreadId(0));
  const int runsBefore = body.runs.load();
  while (body.runs.load() < runsBefore + 10) std::this_thread::yield();
  EXPECT_GE(test::allocationsOfThread(s.workerThreadId(0)), before + 9);
  s.stop();
}

}  // namespace
}  // namespace explorb::rt
