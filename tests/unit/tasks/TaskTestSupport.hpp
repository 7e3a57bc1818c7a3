#pragma once
// Shared by the thread-free task tests (tests/unit/tasks): the test owns the task and calls run()
// itself, one step at a time, as MotorControlTest does; no Scheduler thread is ever started.
//   NotifyProbe: a TaskNotifier whose notify() calls are counted, from a Scheduler that is built
//     but never started (see CountingClock);
//   loopback DDS: a participant on a domain of the test's own, and a bounded poll for samples
//     written in this process to arrive (no timing is asserted, only that they arrive at all).
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "drivers/dds/Participant.hpp"
#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Types.hpp"
#include "realtime/sched/Scheduler.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::app::tasktest {

// A trigger clock that counts its reads. WorkQueue::notify() reads its queue's trigger clock once
// per call (the stamp of the first notification not yet served), and nothing else reads it while
// the scheduler is not started, so the reads are the notifications.
class CountingClock final : public rt::Clock {
 public:
  [[nodiscard]] rt::Nanos now() const noexcept override {
    reads_.fetch_add(1, std::memory_order_relaxed);
    return 0;
  }
  [[nodiscard]] bool isMonotonic() const noexcept override { return false; }
  [[nodiscard]] bool addWakeHook(WakeHook, void*) noexcept override { return true; }
  [[nodiscard]] std::uint64_t reads() const noexcept { return reads_.load(std::memory_order_relaxed); }

 private:
  mutable std::atomic<std::uint64_t> reads_{0};
};

// One data-triggered task on one worker, never started: notifier() is what a task under test is
// given in place of its consumer's, count() how many times it was notified.
class NotifyProbe {
 public:
  NotifyProbe() : scheduler_(kWorkers, kTasks, clock_) {}
  [[nodiscard]] rt::TaskNotifier notifier() noexcept { return scheduler_.notifier("probe"); }
  [[nodiscard]] std::uint64_t count() const noexcept { return clock_.reads(); }

 private:
  static constexpr rt::WorkerSpec kWorkers[] = {{"wq:probe", 0, -1, 64 * 1024}};
  static constexpr rt::TaskSpec kTasks[] = {{"probe", "wq:probe", rt::Trigger::Data, 0, 0, 0}};
  CountingClock clock_;
  rt::Scheduler scheduler_;
};

// A localhost-only participant (the embedded configuration) that discovers no other process: each
// test file uses a domain of its own, and the discovery tag is this process's, so the same test
// running in another process (another build, another worktree, a sanitizer run) is never seen.
[[nodiscard]] inline std::variant<dds::Participant, dds::Status> loopback(std::uint32_t domain) {
  return dds::Participant::create({domain, "<CycloneDDS><Domain id=\"any\"><Discovery><Tag>explorb-unit-" +
                                               std::to_string(getpid()) + "</Tag></Discovery></Domain></CycloneDDS>"});
}

// Calls `step` (which returns true when done) every millisecond for up to `seconds`; true if done.
template <typename Step>
bool pollUntil(Step&& step, double seconds = 10) {
  const rt::Nanos until = rt::monotonicNow() + rt::fromSeconds(seconds);
  while (rt::monotonicNow() < until) {
    if (step()) return true;
    const timespec ms{0, 1000 * 1000};
    nanosleep(&ms, nullptr);
  }
  return step();
}

// A scan over the whole turn, counter-clockwise from -pi, one beam per range (its ranges borrow
// `ranges`), stamped `stamp`: what the simulator's lidar sends on rt/scan.
inline dds::LaserScan scanMessage(std::vector<float>& ranges, rt::Nanos stamp) {
  dds::LaserScan m{};
  m.header.stamp.sec = static_cast<std::int32_t>(stamp / rt::kNanosPerSecond);
  m.header.stamp.nanosec = static_cast<std::uint32_t>(stamp % rt::kNanosPerSecond);
  m.header.frame_id = const_cast<char*>("laser");
  m.angle_min = static_cast<float>(-M_PI);
  m.angle_increment = static_cast<float>(2 * M_PI / static_cast<double>(ranges.size()));
  m.angle_max = m.angle_min + static_cast<float>(ranges.size() - 1) * m.angle_increment;
  m.range_min = 0.1F;
  m.range_max = 12.0F;
  dds::borrow(m.ranges, ranges.data(), static_cast<std::uint32_t>(ranges.size()));
  return m;
}

}  // namespace explorb::app::tasktest
