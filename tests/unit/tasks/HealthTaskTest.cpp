// health: the faults of the drives, the simulator's clock and the lidar in one report, and the
// distance travelled from the wheel odometry; a silent simulator ends the mission (once).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"
#include "firmware_app/tasks/HealthTask.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/unit/tasks/SightRig.hpp"
#include "tests/unit/tasks/TaskRigs.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"

namespace explorb::app {
namespace {

using tasktest::ms;
constexpr std::uint32_t kDomain = 213;
constexpr double kClockLostAfterS = 1.0;

// health and the navigation task it may stop, without drives or sensors unless given.
struct Rig {
  tasktest::IdleSlam slam;
  rt::SimClock mission;
  MotorControlTask idleMotor{nullptr, can::BaseControllerOptions{}};
  MotorControlTask& motor;
  NavigationTask navigation;
  HealthTask health;
  Rig(MotorControlTask* m = nullptr, const sensors::ClockInput* clock = nullptr, sensors::ScanInput* scans = nullptr)
      : motor(m != nullptr ? *m : idleMotor),
        navigation(slam.tracking, scans, mission, motor, nullptr, {}, 5.0),
        health(motor, navigation, clock, scans, slam.tracking, mission, kClockLostAfterS) {}
  HealthReport run(rt::Nanos wallNow) {
    health.run(rt::TaskContext{wallNow, wallNow});
    HealthReport r;
    EXPECT_TRUE(health.report(r)) << "every run publishes a report";
    return r;
  }
};

TEST(HealthTask, WithoutDrivesOrSensorsThereIsNoFault) {
  Rig rig;
  (void)rig.mission.advanceTo(rt::fromSeconds(2));
  const HealthReport r = rig.run(rt::fromSeconds(100));
  EXPECT_EQ(r.stamp, rt::fromSeconds(2)) << "stamped with the mission clock";
  EXPECT_FALSE(r.motorActive);
  EXPECT_EQ(r.faults, 0u);
  EXPECT_EQ(rig.health.faults(), 0u);
  EXPECT_DOUBLE_EQ(r.distance, 0);
  EXPECT_FALSE(rig.health.simulatorLost());
  HealthReport again;
  EXPECT_FALSE(rig.health.report(again)) << "taken";
}

TEST(HealthTask, ReportsTheDrivesAndTheDistanceTheyDrove) {
  tasktest::DriveRig drives;
  Rig rig(&drives.motor);
  auto tick = [&](int cycles, double v) {  // health at 10 Hz beside motor_control at 100 Hz
    HealthReport r;
    for (int i = 0; i < cycles; ++i) {
      drives.motor.command({v, 0, drives.now()});
      drives.cycle();
      if (i % 10 == 9) r = rig.run(drives.now());
    }
    return r;
  };
  HealthReport r = rig.run(drives.now());
  EXPECT_TRUE(r.motorActive);
  EXPECT_NE(r.faults & kFaultDrive, 0u) << "not running yet: the enable sequence";
  r = tick(100, 0);
  ASSERT_EQ(r.motor.mode, can::BaseMode::Running);
  EXPECT_EQ(r.faults, 0u);
  const double before = r.distance;
  {
    const test::AllocationScope scope;
    r = tick(100, 0.1);  // 1 s at 0.1 m/s
    EXPECT_EQ(scope.count(), 0u) << "health (or motor_control) allocated";
  }
  EXPECT_NEAR(r.distance - before, 0.1, 0.02);
  EXPECT_DOUBLE_EQ(rig.health.distance(), r.distance);
  EXPECT_EQ(r.faults, 0u);
  // The drives fall silent: their heartbeats are lost (250 ms), a drive fault.
  drives.drivesAnswer = false;
  r = tick(50, 0.1);
  EXPECT_NE(r.faults & kFaultDrive, 0u);
  EXPECT_FALSE(r.motor.left.alive && r.motor.right.alive);
  EXPECT_EQ(rig.health.faults(), r.faults);
}

TEST(HealthTask, ASilentSimulatorClockAndAStaleScanAreSensorFaults) {
  auto participant = tasktest::loopback(kDomain);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  const dds::Participant& p = std::get<dds::Participant>(participant);
  rt::SimClock sim;
  auto clockCreated = sensors::ClockInput::create(p, sim);
  auto scansCreated = sensors::ScanInput::create(p);
  ASSERT_TRUE(std::holds_alternative<std::unique_ptr<sensors::ClockInput>>(clockCreated));
  ASSERT_TRUE(std::holds_alternative<std::unique_ptr<sensors::ScanInput>>(scansCreated));
  sensors::ClockInput& clock = *std::get<0>(clockCreated);
  sensors::ScanInput& scans = *std::get<0>(scansCreated);
  auto clockWriter = dds::Writer<dds::Clock>::create(p, "rt/clock", dds::qosOf("rt/clock"));
  auto scanWriter = dds::Writer<dds::LaserScan>::create(p, "rt/scan", dds::qosOf("rt/scan"));
  ASSERT_TRUE(std::holds_alternative<dds::Writer<dds::Clock>>(clockWriter));
  ASSERT_TRUE(std::holds_alternative<dds::Writer<dds::LaserScan>>(scanWriter));
  Rig rig(nullptr, &clock, &scans);

  // Before the first clock sample and the first scan: nothing is known to be missing.
  EXPECT_EQ(rig.run(rt::monotonicNow()).faults, 0u);

  dds::Clock c{};
  c.clock.sec = 7;
  ASSERT_TRUE(std::get<0>(clockWriter).write(c).ok());
  std::vector<float> ranges(360, 3.0F);
  ASSERT_TRUE(std::get<0>(scanWriter).write(tasktest::scanMessage(ranges, 7 * rt::kNanosPerSecond)).ok());
  ASSERT_TRUE(tasktest::pollUntil([&] {
    (void)clock.poll();
    (void)scans.poll();
    return clock.received() >= 1 && scans.received() >= 1;
  }));
  const rt::Nanos heard = clock.lastWall();
  ASSERT_GT(heard, 0);

  // Fresh: the clock heard 0.5 s ago (wall time), the scan 0.1 s old (mission time).
  (void)rig.mission.advanceTo(rt::fromSeconds(7.1));
  HealthReport r = rig.run(heard + ms(500));
  EXPECT_EQ(r.faults, 0u);
  EXPECT_NEAR(r.clockAge, 0.5, 1e-9);
  EXPECT_NEAR(r.scanAge, 0.1, 1e-9);
  EXPECT_FALSE(rig.health.simulatorLost());

  // The scan older than navigation's stale limit: a sensor fault, the mission goes on.
  (void)rig.mission.advanceTo(rt::fromSeconds(7.0 + NavigationTask::kStaleS + 0.2));
  r = rig.run(heard + ms(600));
  EXPECT_EQ(r.faults, kFaultSensor);
  EXPECT_FALSE(rig.health.simulatorLost());
  rig.navigation.run(rt::TaskContext{0, 0});
  EXPECT_EQ(rig.navigation.ended(), MissionEnd::None);

  // No clock for longer than clock.lost_after_s of wall time: the simulator is gone, the mission ends.
  r = rig.run(heard + rt::fromSeconds(kClockLostAfterS) + ms(1));
  EXPECT_NE(r.faults & kFaultSensor, 0u);
  EXPECT_TRUE(rig.health.simulatorLost());
  rig.navigation.run(rt::TaskContext{0, 0});
  EXPECT_EQ(rig.navigation.ended(), MissionEnd::SimulatorLost);
  MissionStatus st;
  ASSERT_TRUE(rig.navigation.status(st));
  EXPECT_EQ(st.state, MissionState::Fault);
  EXPECT_EQ(st.v, 0);
  EXPECT_EQ(st.w, 0);
}

TEST(HealthTask, TrackingLostIsATrackingFault) {
  auto participant = tasktest::loopback(216);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  tasktest::SightRig rig(std::move(std::get<dds::Participant>(participant)), {{2.0, 2.0}});
  ASSERT_TRUE(rig.camera && rig.scans && rig.feed.ok());
  HealthTask health(rig.drives.motor, rig.nav, nullptr, rig.scans.get(), rig.tracking, rig.drives.clock,
                    kClockLostAfterS);
  auto report = [&] {
    health.run(rt::TaskContext{rig.drives.now(), rig.drives.now()});
    HealthReport r;
    EXPECT_TRUE(health.report(r));
    return r;
  };
  for (int i = 0; i < 20; ++i) (void)rig.step(true);  // drives enabled, tracking on the wall
  ASSERT_EQ(rig.tracking.counters().state.load(), static_cast<int>(slam::TrackingState::Ok));
  EXPECT_EQ(report().faults, 0u) << "drives running, scan fresh, tracking OK";
  for (int i = 0; i < 20 && rig.tracking.counters().state.load() != static_cast<int>(slam::TrackingState::Lost); ++i)
    (void)rig.step(false);
  ASSERT_EQ(rig.tracking.counters().state.load(), static_cast<int>(slam::TrackingState::Lost));
  const HealthReport r = report();
  EXPECT_EQ(r.faults, kFaultTracking);
  EXPECT_EQ(health.faults(), kFaultTracking);
  EXPECT_FALSE(health.simulatorLost()) << "a tracking fault does not end the mission here (navigation recovers)";
}

}  // namespace
}  // namespace explorb::app
