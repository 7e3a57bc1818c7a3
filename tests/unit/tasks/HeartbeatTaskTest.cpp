// heartbeat: each run is one beat, stamped with the run's time; nothing is allocated.
#include <gtest/gtest.h>

#include "firmware_app/tasks/HeartbeatTask.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::app {
namespace {

constexpr rt::Nanos ms(std::int64_t v) { return v * rt::kNanosPerMilli; }

TEST(HeartbeatTask, CountsBeatsAndKeepsTheLastRunsTime) {
  HeartbeatTask task;
  EXPECT_EQ(task.beats(), 0u);
  EXPECT_EQ(task.lastBeat(), 0);
  const test::AllocationScope scope;
  for (int i = 1; i <= 25; ++i) {
    const rt::Nanos t = ms(100 * i);
    task.run(rt::TaskContext{t + ms(3), t});  // started 3 ms after its release
    EXPECT_EQ(task.beats(), static_cast<std::uint64_t>(i));
    EXPECT_EQ(task.lastBeat(), t + ms(3)) << "the run's time, not its release";
  }
  EXPECT_EQ(scope.count(), 0u) << "heartbeat allocated";
}

}  // namespace
}  // namespace explorb::app
