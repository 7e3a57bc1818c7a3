// motor_control on the real-time path: once running, a cycle (frames in, controller, frames out,
// status out) allocates nothing, and it drives the (emulated) drives. Single-threaded with a
// hand-driven clock: the drives step between the task's runs on an in-process bus.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/transport/VirtualBus.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "sim_bridge/simulator/drives/DriveBus.hpp"
#include "realtime/time/Clock.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::app {
namespace {

constexpr rt::Nanos ms(std::int64_t v) { return v * rt::kNanosPerMilli; }

// The task's bus and two emulated drives on an in-process bus, time driven by hand: the drives
// poll every millisecond between the task's 10 ms cycles.
struct Rig {
  can::VirtualBus bus;
  can::Transport& masterEnd = bus.connect(1024);
  can::Transport& drivesEnd = bus.connect(1024);
  sim::drives::DriveBus drives{drivesEnd};
  rt::Nanos t = 0;
  Rig() {
    for (can::canopen::NodeId n : {1, 2}) (void)drives.add({.node = n, .modeOfOperation = 3});
    (void)drives.step(t);  // boot-up
    (void)masterEnd.send(can::canopen::nmtCommand(can::canopen::NmtCommand::Start, 0));
  }
  void cycle(MotorControlTask& task, double v) {
    task.command({v, 0, t});
    task.run(rt::TaskContext{t, t});
    for (int k = 1; k <= 10; ++k) (void)drives.step(t + ms(k));
    t += ms(10);
  }
};

TEST(MotorControl, RunningCyclesAllocateNothingAndDriveTheWheels) {
  Rig rig;
  MotorControlTask task(&rig.masterEnd, can::BaseControllerOptions{});
  for (int i = 0; i < 100; ++i) rig.cycle(task, 0.1);  // 1 s: enable sequence, then moving
  MotorStatus s;
  ASSERT_TRUE(task.status(s));
  ASSERT_EQ(s.mode, can::BaseMode::Running);
  const double x0 = s.odometry.x;
  {
    const test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) rig.cycle(task, 0.1);
    EXPECT_EQ(scope.count(), 0u) << "motor_control allocated on the real-time path";
  }
  ASSERT_TRUE(task.status(s));
  EXPECT_NEAR(s.odometry.x - x0, 0.1, 0.01) << "1 s at 0.1 m/s";
  EXPECT_GT(rig.drives.drive(1)->velocityCounts(), 0);
  // Each odometry reader has its own mailbox: both see the newest sample.
  StampedOdometry nav, tracking;
  ASSERT_TRUE(task.odometry(OdometryReader::Navigation, nav));
  ASSERT_TRUE(task.odometry(OdometryReader::Tracking, tracking));
  EXPECT_EQ(nav.stamp, tracking.stamp);
  EXPECT_DOUBLE_EQ(nav.odometry.x, s.odometry.x);
  EXPECT_FALSE(task.odometry(OdometryReader::Tracking, tracking)) << "taken";
}

TEST(OdometryHistory, InterpolatesInsideExtrapolatesAfterAndRefusesFarStamps) {
  OdometryHistory h;
  can::Odometry o;
  EXPECT_FALSE(h.at(0, o));
  // Turning through +-pi at 1 rad/s while driving at 0.2 m/s, a sample every 30 ms.
  for (int k = 0; k <= 10; ++k) {
    const double yaw = std::remainder(3.0 + 0.03 * k, 2 * M_PI);
    h.push({ms(30 * k), {0.006 * k, 0, yaw, 0.2, 1.0}});
  }
  ASSERT_TRUE(h.at(ms(45), o));
  EXPECT_NEAR(o.x, 0.009, 1e-12);
  EXPECT_NEAR(std::remainder(o.yaw - (3.0 + 0.045), 2 * M_PI), 0, 1e-12) << "unwrapped across pi";
  ASSERT_TRUE(h.at(ms(310), o, ms(100)));  // 10 ms after the newest sample: at its velocity
  EXPECT_NEAR(std::remainder(o.yaw - (3.0 + 0.31), 2 * M_PI), 0, 1e-12);
  EXPECT_NEAR(o.x, 0.06 + 0.2 * std::cos(h.newest().odometry.yaw) * 0.01, 1e-12);
  EXPECT_FALSE(h.at(ms(450), o, ms(100))) << "further than the gap after the newest";
  EXPECT_TRUE(h.at(ms(450), o)) << "no gap given: extrapolated";
  EXPECT_DOUBLE_EQ(h.first().odometry.x, 0);
}

// A bus whose sends take 0.5 ms each (four frames a cycle): every cycle overruns a 1 ms budget.
class SlowBus final : public can::Transport {
 public:
  explicit SlowBus(can::Transport& inner) : inner_(inner) {}
  bool send(const can::CanFrame& f) noexcept override {
    const rt::Nanos until = rt::monotonicNow() + rt::kNanosPerMilli / 2;
    while (rt::monotonicNow() < until) {
    }
    return inner_.send(f);
  }
  bool receive(can::CanFrame& out, rt::Nanos timeout) noexcept override { return inner_.receive(out, timeout); }
  [[nodiscard]] can::TransportStatus status() const noexcept override { return inner_.status(); }

 private:
  can::Transport& inner_;
};

TEST(MotorControl, RepeatedOverrunsHoldAQuickStop) {
  Rig rig;
  SlowBus slow(rig.masterEnd);
  MotorControlTask generous(&slow, can::BaseControllerOptions{}, 100 * rt::kNanosPerMilli);
  for (int i = 0; i < 50; ++i) rig.cycle(generous, 0.1);
  MotorStatus s;
  ASSERT_TRUE(generous.status(s));
  ASSERT_EQ(s.mode, can::BaseMode::Running) << "2 ms cycles are within a 100 ms budget";
  EXPECT_FALSE(s.overrunStop);
  // The same drives, now with the table's 1 ms budget: three overruns in a row stop the base.
  MotorControlTask strict(&slow, can::BaseControllerOptions{}, rt::kNanosPerMilli);
  for (int i = 0; i < 60; ++i) rig.cycle(strict, 0.1);
  ASSERT_TRUE(strict.status(s));
  EXPECT_TRUE(s.overrunStop);
  EXPECT_EQ(s.mode, can::BaseMode::Latched);
  EXPECT_EQ(rig.drives.drive(1)->state(), can::cia402::State::QuickStopActive);
  EXPECT_EQ(rig.drives.drive(1)->velocityCounts(), 0);
}

}  // namespace
}  // namespace explorb::app
