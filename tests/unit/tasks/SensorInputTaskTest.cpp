// sensor_input: each run takes what DDS has on rt/clock and rt/scan (a loopback participant of
// the test's own) into the SimClock and the scan mailbox; either input may be absent.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"
#include "firmware_app/tasks/SensorInputTask.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"

namespace explorb::app {
namespace {

constexpr std::uint32_t kDomain = 211;

dds::Time timeOf(rt::Nanos t) {
  return {static_cast<std::int32_t>(t / rt::kNanosPerSecond), static_cast<std::uint32_t>(t % rt::kNanosPerSecond)};
}

using tasktest::scanMessage;

template <typename T>
T take(std::variant<T, dds::Status> v) {
  if (auto* s = std::get_if<dds::Status>(&v)) ADD_FAILURE() << s->message();
  return std::move(std::get<T>(v));
}

TEST(SensorInputTask, WithoutInputsARunDoesNothing) {
  SensorInputTask task(nullptr, nullptr);
  for (int i = 0; i < 3; ++i) task.run(rt::TaskContext{i, i});  // no input to poll: must not touch any
}

TEST(SensorInputTask, MovesTheSimClockAndHandsOnTheNewestScan) {
  auto participant = tasktest::loopback(kDomain);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  const dds::Participant& p = std::get<dds::Participant>(participant);
  rt::SimClock sim;
  auto clock = take(sensors::ClockInput::create(p, sim));
  auto scans = take(sensors::ScanInput::create(p));
  ASSERT_TRUE(clock && scans);
  auto clockWriter = take(dds::Writer<dds::Clock>::create(p, "rt/clock", dds::qosOf("rt/clock")));
  auto scanWriter = take(dds::Writer<dds::LaserScan>::create(p, "rt/scan", dds::qosOf("rt/scan")));
  SensorInputTask task(scans.get(), clock.get());
  rt::Nanos t = 0;
  auto run = [&] { task.run(rt::TaskContext{t, t}); };

  // Nothing written yet: nothing taken.
  run();
  EXPECT_EQ(sim.now(), 0);
  EXPECT_EQ(clock->received(), 0u);
  sensors::LaserScan out;
  EXPECT_FALSE(scans->latest(out));

  // The clock: the SimClock follows the newest sample; an older one is counted out of order.
  dds::Clock c{};
  c.clock = timeOf(rt::fromSeconds(12.5));
  ASSERT_TRUE(clockWriter.write(c).ok());
  ASSERT_TRUE(tasktest::pollUntil([&] {
    run();
    return clock->received() >= 1;
  }));
  EXPECT_EQ(sim.now(), rt::fromSeconds(12.5));
  EXPECT_GT(clock->lastWall(), 0) << "the wall time of the sample, for health";
  c.clock = timeOf(rt::fromSeconds(12.0));
  ASSERT_TRUE(clockWriter.write(c).ok());
  ASSERT_TRUE(tasktest::pollUntil([&] {
    run();
    return clock->received() >= 2;
  }));
  EXPECT_EQ(sim.now(), rt::fromSeconds(12.5)) << "time never goes back";
  EXPECT_EQ(clock->outOfOrder(), 1u);

  // A scan: copied whole into the mailbox, taken once.
  std::vector<float> ranges(360, 2.5F);
  ranges[90] = 0.75F;
  ASSERT_TRUE(scanWriter.write(scanMessage(ranges, rt::fromSeconds(12.4))).ok());
  ASSERT_TRUE(tasktest::pollUntil([&] {
    run();
    return scans->received() >= 1;
  }));
  ASSERT_TRUE(scans->latest(out));
  EXPECT_EQ(out.stamp, rt::fromSeconds(12.4));
  EXPECT_EQ(out.count, 360);
  EXPECT_FLOAT_EQ(out.ranges[90], 0.75F);
  EXPECT_FLOAT_EQ(out.ranges[91], 2.5F);
  EXPECT_FLOAT_EQ(out.angleMin, static_cast<float>(-M_PI));
  EXPECT_EQ(scans->lastStamp(), rt::fromSeconds(12.4));
  EXPECT_FALSE(scans->latest(out)) << "taken";

  // A scan with more beams than the fixed-size scan holds is refused, not truncated.
  std::vector<float> tooMany(sensors::LaserScan::kMaxBeams + 1, 1.0F);
  ASSERT_TRUE(scanWriter.write(scanMessage(tooMany, rt::fromSeconds(12.5))).ok());
  ASSERT_TRUE(tasktest::pollUntil([&] {
    run();
    return scans->rejected() >= 1 || scans->received() >= 2;
  }));
  EXPECT_EQ(scans->rejected(), 1u);
  EXPECT_EQ(scans->received(), 1u);
  EXPECT_FALSE(scans->latest(out));

  // A scan stamped no later than the newest one (late, or the same again) is refused and counted:
  // the newer scan stands, and its age is what navigation and health see (SPEC section 8).
  for (const double stamp : {12.3, 12.4}) {
    const std::uint64_t before = scans->outOfOrder();
    ASSERT_TRUE(scanWriter.write(scanMessage(ranges, rt::fromSeconds(stamp))).ok());
    ASSERT_TRUE(tasktest::pollUntil([&] {
      run();
      return scans->outOfOrder() > before || scans->received() >= 2;
    }));
  }
  EXPECT_EQ(scans->outOfOrder(), 2u);
  EXPECT_EQ(scans->received(), 1u);
  EXPECT_EQ(scans->lastStamp(), rt::fromSeconds(12.4));
  EXPECT_FALSE(scans->latest(out));
}

}  // namespace
}  // namespace explorb::app
