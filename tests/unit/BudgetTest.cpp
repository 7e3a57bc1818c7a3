// Budget accounting: the histogram's error bound, and TaskStats' counters and snapshots.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <thread>
#include <vector>

#include "realtime/budget/Histogram.hpp"
#include "realtime/budget/StallWitness.hpp"
#include "realtime/budget/TaskStats.hpp"

namespace explorb::rt {
namespace {

TEST(Histogram, BucketsTileTheRangeWithBoundedWidth) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100000; ++i) {
    const Nanos v = static_cast<Nanos>(rng() >> (21 + rng() % 43));  // 0 .. 2^43 - 1: the covered range
    const std::size_t b = Histogram::bucketOf(v);
    ASSERT_LT(b, Histogram::kBuckets);
    ASSERT_LE(Histogram::lowerBound(b), v);
    ASSERT_GT(Histogram::lowerBound(b) + Histogram::width(b), v);
    if (v >= 16) {
      ASSERT_LE(static_cast<double>(Histogram::width(b)) / static_cast<double>(v), 1.0 / 16);
    }
  }
  EXPECT_EQ(Histogram::bucketOf(-5), 0u);
  EXPECT_EQ(Histogram::bucketOf(Nanos{1} << 50), Histogram::kBuckets - 1) << "larger values clamp";
  EXPECT_EQ(Histogram::lowerBound(Histogram::kBuckets - 1) + Histogram::width(Histogram::kBuckets - 1), Nanos{1} << 43);
}

TEST(Histogram, QuantilesWithinTheStatedError) {
  std::mt19937_64 rng(2);
  std::lognormal_distribution<double> dist(13.0, 1.0);  // ~0.4 ms median, long tail
  Histogram h;
  std::vector<Nanos> values;
  for (int i = 0; i < 20000; ++i) {
    values.push_back(static_cast<Nanos>(dist(rng)));
    h.record(values.back());
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const auto exact = static_cast<double>(values[static_cast<std::size_t>(q * 20000) - 1]);
    EXPECT_NEAR(static_cast<double>(h.quantile(q)), exact, exact * 0.0625) << "q = " << q;
  }
  EXPECT_EQ(h.total(), 20000u);
  h.reset();
  EXPECT_EQ(h.quantile(0.5), 0);
}

TEST(TaskStats, CountsRunsOverrunsMissesAndJitter) {
  TaskStats s;
  s.recordRun(1000, 50, false, false);
  s.recordRun(3000, -20, true, false);
  s.recordRun(2000, 400, false, true);
  s.recordSkipped(4);
  const TaskStatsSnapshot snap = s.snapshot();
  EXPECT_EQ(snap.runs, 3u);
  EXPECT_EQ(snap.lastExec, 2000);
  EXPECT_EQ(snap.meanExec, 2000);
  EXPECT_EQ(snap.maxExec, 3000);
  EXPECT_EQ(snap.budgetOverruns, 1u);
  EXPECT_EQ(snap.deadlineMisses, 1u);
  EXPECT_EQ(snap.skippedReleases, 4u);
  EXPECT_EQ(snap.lastJitter, 400);
  EXPECT_EQ(snap.minJitter, -20);
  EXPECT_EQ(snap.maxJitter, 400);
  EXPECT_LE(snap.p99Exec, snap.maxExec);
  EXPECT_NEAR(static_cast<double>(snap.p50Exec), 2000, 2000 * 0.0625);
  EXPECT_NEAR(static_cast<double>(snap.p99AbsJitter), 400, 400 * 0.0625);
}

TEST(TaskStats, EmptySnapshotIsZero) {
  const TaskStatsSnapshot snap = TaskStats{}.snapshot();
  EXPECT_EQ(snap.runs, 0u);
  EXPECT_EQ(snap.meanExec, 0);
  EXPECT_EQ(snap.p99Exec, 0);
}

// A reader on another thread always sees a consistent record: with exec = jitter = run number,
// the mean can never exceed the maximum, and the last value is the maximum.
TEST(TaskStats, ConcurrentReaderSeesConsistentSnapshots) {
  TaskStats s;
  constexpr int kRuns = 100000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 1; i <= kRuns; ++i) s.recordRun(i, i, false, false);
    done = true;
  });
  std::uint64_t lastRuns = 0;
  std::uint64_t consistentReads = 0;
  bool finished = false;
  do {
    finished = done.load();
    const TaskStatsSnapshot snap = s.snapshot();
    ASSERT_GE(snap.runs, lastRuns);
    lastRuns = snap.runs;
    if (snap.runs == 0 || !snap.consistent) continue;
    ++consistentReads;
    ASSERT_EQ(snap.lastExec, static_cast<Nanos>(snap.runs));
    ASSERT_EQ(snap.maxExec, static_cast<Nanos>(snap.runs));
    ASSERT_LE(snap.meanExec, snap.maxExec);
  } while (!finished);
  writer.join();
  EXPECT_GT(consistentReads, 0u);
  EXPECT_TRUE(s.snapshot().consistent);
  EXPECT_EQ(s.snapshot().runs, static_cast<std::uint64_t>(kRuns));
}

// The stall witness: a miss the machine's stall made late is counted preempted; one the stall
// cannot account for, or one no stall overlaps, stays a miss of its own.
constexpr Nanos kMs = kNanosPerMilli;

// A motor_control-like run of 10 ms period, released at `release`: it was free at the release and
// ended `late` ms after its deadline. Records the miss the way WorkQueue does.
void recordMiss(TaskStats& s, Nanos release, Nanos late, int cpu = 0) {
  s.recordRun(10 * kMs + late, 0, true, true, false);
  s.recordLateRun({release, release + 10 * kMs + late, late, false, cpu});
}

TEST(StallWitness, AMissAStallCoversIsPreemptedOneItCannotCoverStaysItsOwn) {
  std::array<TaskStats, 2> stats;
  StallWitness w(stats, StallWitnessSpec{});
  const Nanos t0 = 1'000 * kMs;
  // The machine stood still from t0 + 1 ms to t0 + 13 ms: the witness, due at t0 + 2 ms, ran at 13.
  w.observe(0, t0 + 2 * kMs, t0 + 13 * kMs, 0);
  recordMiss(stats[0], t0, 2 * kMs);   // 2 ms late, 11 ms of it stalled
  recordMiss(stats[1], t0, 40 * kMs);  // 40 ms late: the stall explains 11 of them
  w.sweep(t0 + 60 * kMs);
  EXPECT_EQ(stats[0].snapshot().preemptedMisses, 1u);
  EXPECT_EQ(stats[1].snapshot().preemptedMisses, 0u) << "waits for a stall that may still be seen";
  w.sweep(t0 + 400 * kMs);
  EXPECT_EQ(stats[1].snapshot().preemptedMisses, 0u);
  EXPECT_EQ(stats[1].snapshot().deadlineMisses, 1u);
  LateRun left;
  EXPECT_FALSE(stats[1].peekLateRun(left)) << "given up after settle";
  const StallWitnessCounters c = w.counters();
  EXPECT_EQ(c.stalls, 1u);
  EXPECT_EQ(c.longestStall, 11 * kMs);
  EXPECT_EQ(c.missesExplained, 1u);
}

TEST(StallWitness, ABudgetOverrunAStallCoversIsCountedStalled) {
  std::array<TaskStats, 1> stats;
  StallWitness w(stats, StallWitnessSpec{});
  const Nanos t0 = 3'000 * kMs;
  w.observe(0, t0 + 2 * kMs, t0 + 30 * kMs, 0);  // 28 ms stood still
  // A 100 ms-budget run from t0 - 50 ms that took 120 ms, and one that took 160 ms.
  for (const Nanos took : {120 * kMs, 160 * kMs}) {
    stats[0].recordRun(took, 0, true, false);
    stats[0].recordLateRun({t0 - 50 * kMs, t0 - 50 * kMs + took, took - 100 * kMs, true, 0});
  }
  w.sweep(t0 + 400 * kMs);
  const TaskStatsSnapshot snap = stats[0].snapshot();
  EXPECT_EQ(snap.budgetOverruns, 2u);
  EXPECT_EQ(snap.overrunsStalled, 1u) << "120 ms less 28 stalled is inside the budget, 160 less 28 is not";
  EXPECT_EQ(snap.preemptedMisses, 0u);
  EXPECT_EQ(w.counters().overrunsExplained, 1u);
  EXPECT_EQ(w.counters().missesExplained, 0u);
}

TEST(StallWitness, AMissRecordedBeforeTheStallIsSeenWaitsForIt) {
  std::array<TaskStats, 1> stats;
  StallWitness w(stats, StallWitnessSpec{});
  const Nanos t0 = 5'000 * kMs;
  recordMiss(stats[0], t0, 3 * kMs);
  w.observe(0, t0 - 2 * kMs, t0 - 2 * kMs, 0);  // on time: no stall
  w.sweep(t0 + 14 * kMs);
  EXPECT_EQ(stats[0].snapshot().preemptedMisses, 0u);
  w.observe(0, t0 + 1 * kMs, t0 + 12 * kMs, 0);  // the witness ran after the task had recorded its miss
  w.sweep(t0 + 12 * kMs);
  EXPECT_EQ(stats[0].snapshot().preemptedMisses, 1u);
}

TEST(StallWitness, ALateWakeUpTheGuestCausedIsNoStall) {
  std::array<TaskStats, 1> stats;
  StallWitness w(stats, StallWitnessSpec{});
  const Nanos t0 = 9'000 * kMs;
  w.observe(0, t0, t0 + 12 * kMs, 11'500'000);              // 12 ms late, 11.5 ms of it waiting runnable
  w.observe(0, t0 + 20 * kMs, t0 + 20 * kMs + 900'000, 0);  // 0.9 ms late: under the threshold
  recordMiss(stats[0], t0, 2 * kMs);
  w.sweep(t0 + 500 * kMs);
  EXPECT_EQ(w.counters().stalls, 0u);
  EXPECT_EQ(w.counters().wakeups, 2u);
  EXPECT_EQ(stats[0].snapshot().preemptedMisses, 0u);
}

// The host holds one vCPU alone as well: a stall of CPU 1 does not excuse a run on CPU 0, nor a
// run whose CPU is unknown; it does excuse the run on CPU 1.
TEST(StallWitness, AStallExplainsOnlyTheRunsOfItsOwnCpu) {
  std::array<TaskStats, 3> stats;
  StallWitness w(stats, StallWitnessSpec{});
  const Nanos t0 = 7'000 * kMs;
  w.observe(0, t0 + 2 * kMs, t0 + 2 * kMs, 0);              // CPU 0 on time
  w.observe(1, t0 + 2 * kMs, t0 + 13 * kMs, 0);             // CPU 1 stood still for 11 ms
  w.observe(StallWitness::kMaxCpus, t0, t0 + 50 * kMs, 0);  // no such witness: ignored
  recordMiss(stats[0], t0, 2 * kMs, 0);
  recordMiss(stats[1], t0, 2 * kMs, 1);
  recordMiss(stats[2], t0, 2 * kMs, -1);
  w.sweep(t0 + 400 * kMs);
  EXPECT_EQ(stats[0].snapshot().preemptedMisses, 0u) << "CPU 0 ran throughout";
  EXPECT_EQ(stats[1].snapshot().preemptedMisses, 1u);
  EXPECT_EQ(stats[2].snapshot().preemptedMisses, 0u) << "a run on an unknown CPU stays its own";
  EXPECT_EQ(w.counters().stalls, 1u);
  EXPECT_EQ(w.counters().wakeups, 2u);
}

TEST(StallWitness, OnlyEightMissesWaitAndTheRestStayMisses) {
  std::array<TaskStats, 1> stats;
  StallWitness w(stats, StallWitnessSpec{});
  const Nanos t0 = 2'000 * kMs;
  for (int i = 0; i < 12; ++i) recordMiss(stats[0], t0, kMs);
  w.observe(0, t0 + kMs, t0 + 12 * kMs, 0);
  w.sweep(t0 + 12 * kMs);
  const TaskStatsSnapshot snap = stats[0].snapshot();
  EXPECT_EQ(snap.deadlineMisses, 12u);
  EXPECT_EQ(snap.preemptedMisses, TaskStats::kPendingLateRuns);
}

}  // namespace
}  // namespace explorb::rt
