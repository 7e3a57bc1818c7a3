#include "realtime/sched/WakeEvent.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "realtime/time/Clock.hpp"

namespace explorb::rt {
namespace {

TEST(WakeEvent, NotifyBeforeWaitIsKept) {
  WakeEvent e;
  e.notify();
  EXPECT_TRUE(e.waitUntil(monotonicNow() + kNanosPerSecond));
  EXPECT_FALSE(e.waitUntil(monotonicNow())) << "a notification is consumed by one wait";
}

TEST(WakeEvent, TimesOutAtTheAbsoluteDeadline) {
  WakeEvent e;
  const Nanos deadline = monotonicNow() + 20 * kNanosPerMilli;
  EXPECT_FALSE(e.waitUntil(deadline));
  EXPECT_GE(monotonicNow(), deadline) << "never returns before the deadline";
}

TEST(WakeEvent, NotifyFromAnotherThreadWakesTheSleeper) {
  WakeEvent e;
  std::thread notifier([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    e.notify();
  });
  const Nanos start = monotonicNow();
  EXPECT_TRUE(e.waitUntil(kNever));
  EXPECT_LT(monotonicNow() - start, 5 * kNanosPerSecond);
  notifier.join();
}

}  // namespace
}  // namespace explorb::rt
