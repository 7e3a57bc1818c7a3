// Timing label: a 100 Hz periodic task on a real worker thread for 5 s on this machine, with a
// bare clock_nanosleep(TIMER_ABSTIME) loop at the same priority running alongside as the peer, so
// the figures say how much of the lateness is the scheduler's and how much is the machine's.
//
// Two tolerance profiles (EXPLORB_TIMING_PROFILE):
//   noisy (default; the 2-core development and CI VMs): the host deschedules whole vCPUs, and even
//     the bare peer wakes 10-240 ms late (measured over 8 runs: lateness p50 0.03-0.05 ms, p99
//     19-190 ms, 3-25 % of releases a period or more late, varying with the host's load). No
//     absolute bound on late releases holds there, so asserted: never early; no drift (releases on
//     the start + i*period grid); median start jitter <= 1 ms; and the task's late releases
//     (skipped or past the deadline) at most the peer's + 5 points: the scheduler adds no
//     lateness of its own.
//   strict (a robot computer, PREEMPT_RT, SCHED_FIFO granted): zero deadline misses, zero skipped
//     releases, max start jitter <= 1 ms.
// Measured figures are printed and attached to the test result as properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <pthread.h>
#include <thread>
#include <vector>

#include "realtime/sched/Scheduler.hpp"
#include "realtime/startup/Startup.hpp"

namespace explorb::rt {
namespace {

constexpr Nanos kPeriod = 10 * kNanosPerMilli;
constexpr int kReleases = 500;  // 5 s at 100 Hz
constexpr int kPriority = 80;

// About 50 us of arithmetic per run, like a small control law.
class Work final : public Runnable {
 public:
  void run(const TaskContext&) noexcept override {
    const Nanos until = monotonicNow() + 50 * kNanosPerMicro;
    double x = 1.0;
    while (monotonicNow() < until) x = x * 1.0000001 + 1e-9;
    sink.store(x, std::memory_order_relaxed);
  }
  std::atomic<double> sink{0};
};

// The peer: the textbook periodic loop with no scheduler around it.
struct BareLoop {
  std::vector<Nanos> lateness;
  void run() {
    setRealtimePriority(kPriority);
    lateness.reserve(kReleases);
    const Nanos t0 = monotonicNow() + kNanosPerMilli;
    for (int i = 0; i < kReleases; ++i) {
      const Nanos due = t0 + i * kPeriod;
      const timespec ts{static_cast<time_t>(due / kNanosPerSecond), static_cast<long>(due % kNanosPerSecond)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      lateness.push_back(monotonicNow() - due);
    }
  }
  [[nodiscard]] double lateFraction() const {
    return static_cast<double>(std::count_if(lateness.begin(), lateness.end(), [](Nanos l) { return l >= kPeriod; })) /
           static_cast<double>(lateness.size());
  }
  [[nodiscard]] Nanos quantile(double q) const {
    std::vector<Nanos> v = lateness;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  }
};

TEST(PeriodicTiming, HundredHertzForFiveSeconds) {
  const char* profile = std::getenv("EXPLORB_TIMING_PROFILE");
  const bool strict = profile != nullptr && std::strcmp(profile, "strict") == 0;
  for (const StepResult& r : setupProcess({false, 0, true})) std::printf("%s: %s\n", r.step.c_str(), r.message.c_str());

  constexpr WorkerSpec workers[] = {{"wq:timing", kPriority, -1, 256 * 1024}};
  constexpr TaskSpec tasks[] = {{"control_100hz", "wq:timing", Trigger::Periodic, kPeriod, kNanosPerMilli, 0}};
  Scheduler s(workers, tasks);
  Work body;
  ASSERT_TRUE(s.bind("control_100hz", body));
  ASSERT_EQ(s.start(), "");
  BareLoop peer;
  std::thread peerThread([&] { peer.run(); });
  const auto reports = s.workerReports();
  const bool fifo = !reports.empty() && !reports[0].steps.empty() && reports[0].steps[0].ok;
  peerThread.join();  // 5 s
  s.stop();

  const TaskStatsSnapshot st = s.stats(0).snapshot();
  const std::uint64_t releases = st.runs + st.skippedReleases;
  const double lateFraction =
      static_cast<double>(st.skippedReleases + st.deadlineMisses) / static_cast<double>(releases);
  std::printf("profile %s, %s\n", strict ? "strict" : "noisy", fifo ? "SCHED_FIFO 80" : "SCHED_OTHER (FIFO refused)");
  std::printf(
      "explorb worker: releases %llu (runs %llu, skipped %llu), deadline misses %llu, late %.1f %%, "
      "jitter p50 %.3f ms p99 %.3f ms max %.3f ms, exec p99 %.3f ms\n",
      static_cast<unsigned long long>(releases), static_cast<unsigned long long>(st.runs),
      static_cast<unsigned long long>(st.skippedReleases), static_cast<unsigned long long>(st.deadlineMisses),
      100 * lateFraction, toMillis(st.p50AbsJitter), toMillis(st.p99AbsJitter), toMillis(st.maxJitter),
      toMillis(st.p99Exec));
  std::printf("bare clock_nanosleep peer: late %.1f %%, lateness p50 %.3f ms p99 %.3f ms max %.3f ms\n",
              100 * peer.lateFraction(), toMillis(peer.quantile(0.5)), toMillis(peer.quantile(0.99)),
              toMillis(peer.quantile(1.0)));
  ::testing::Test::RecordProperty("jitter_p50_us", static_cast<int>(st.p50AbsJitter / kNanosPerMicro));
  ::testing::Test::RecordProperty("jitter_p99_us", static_cast<int>(st.p99AbsJitter / kNanosPerMicro));
  ::testing::Test::RecordProperty("late_permille", static_cast<int>(1000 * lateFraction));
  ::testing::Test::RecordProperty("peer_late_permille", static_cast<int>(1000 * peer.lateFraction()));

  EXPECT_GE(st.minJitter, 0) << "a release never starts early";
  EXPECT_GE(releases, static_cast<std::uint64_t>(kReleases - 2)) << "releases drifted off the grid";
  EXPECT_LE(releases, static_cast<std::uint64_t>(kReleases + 2)) << "releases drifted off the grid";
  if (strict) {
    EXPECT_EQ(st.deadlineMisses, 0u);
    EXPECT_EQ(st.skippedReleases, 0u);
    EXPECT_LE(st.maxJitter, kNanosPerMilli);
  } else {
    EXPECT_LE(st.p50AbsJitter, kNanosPerMilli);
    EXPECT_LE(lateFraction, peer.lateFraction() + 0.05) << "the scheduler adds lateness of its own";
  }
}

}  // namespace
}  // namespace explorb::rt
