// navigation: the mission's velocity to motor_control. Without a route it holds the base still;
// with one but before the SLAM has a map it looks around (a pause, a step of a turn on the wheel
// odometry, a pause, ...) and gives up after two turns; a stop request ends the mission. The
// drives are emulated (DriveRig), so the command it sends turns the wheels it then reads back.
// With sight (the SLAM tracking a rendered wall, fed by camera_input over loopback DDS, and lidar
// scans through sensor_input) it follows the route, and a LOST view starts the recovery. Once
// warmed up a run allocates nothing, on any of these paths (wq:nav is a real-time worker).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "firmware_app/tasks/NavigationTask.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/unit/tasks/SightRig.hpp"
#include "tests/unit/tasks/TaskRigs.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"

namespace explorb::app {
namespace {

using tasktest::ms;

struct Rig {
  tasktest::IdleSlam slam;
  tasktest::DriveRig drives;
  NavigationTask nav;
  std::uint64_t navAllocations{0};
  explicit Rig(std::unique_ptr<mission::RouteFollower> follower)
      : nav(slam.tracking, nullptr, drives.clock, drives.motor, std::move(follower), {1.0, 2.0, 0.0}, 5.0) {}
  // `cycles` of motor_control (10 ms each), navigation every fifth (20 Hz); its newest status.
  MissionStatus run(int cycles) {
    MissionStatus s{};
    for (int i = 0; i < cycles; ++i) {
      if (i % 5 == 0) {
        const test::AllocationScope scope;
        nav.run(rt::TaskContext{drives.now(), drives.now()});
        navAllocations += scope.count();
        EXPECT_TRUE(nav.status(s)) << "every run publishes its status";
      }
      drives.cycle();
    }
    return s;
  }
  double yaw() {
    MotorStatus m;
    while (drives.motor.status(m)) yaw_ = m.odometry.yaw;
    return yaw_;
  }
  double yaw_{0};
};

std::unique_ptr<mission::RouteFollower> route() {
  return std::make_unique<mission::RouteFollower>(std::vector<mapping::Point>{{3, 2}, {3, 4}});
}

TEST(NavigationTask, WithoutARouteTheBaseIsHeldStillUntilStopped) {
  Rig rig(nullptr);
  MissionStatus s = rig.run(100);
  rig.navAllocations = 0;
  s = rig.run(200);
  EXPECT_EQ(rig.navAllocations, 0u) << "navigation allocated after warm-up";
  EXPECT_EQ(s.state, MissionState::Idle);
  EXPECT_EQ(s.v, 0);
  EXPECT_EQ(s.w, 0);
  EXPECT_EQ(s.waypoints, 0);
  EXPECT_EQ(s.stamp, rig.drives.now() - ms(50)) << "stamped with the mission clock at the last run";
  EXPECT_EQ(rig.nav.ended(), MissionEnd::None);
  rig.nav.requestStop(MissionEnd::Stopped);
  s = rig.run(5);
  EXPECT_EQ(rig.nav.ended(), MissionEnd::Stopped);
  EXPECT_EQ(s.state, MissionState::Stopped);
  EXPECT_DOUBLE_EQ(rig.nav.origin().x, 1.0) << "tracking never started: the start pose";
}

TEST(NavigationTask, BeforeTheMapExistsItLooksAroundInStepsOnTheWheels) {
  Rig rig(route());
  // The enable sequence and the first pause (kLookPause) at the start: still.
  MissionStatus s = rig.run(100);
  EXPECT_EQ(s.state, MissionState::Exploring);
  EXPECT_EQ(s.waypoints, 2);
  EXPECT_EQ(s.w, 0);
  s = rig.run(60);  // 1.6 s: the pause is over, the first step of the turn began
  EXPECT_EQ(s.v, 0);
  EXPECT_DOUBLE_EQ(s.w, NavigationTask::kLookSpeed);
  // It turns until the odometry says a step is done, then pauses again.
  const double yaw0 = rig.yaw();
  bool paused = false;
  for (int i = 0; i < 100 && !paused; ++i) paused = rig.run(5).w == 0;
  ASSERT_TRUE(paused) << "the step never ended";
  const double turned = std::remainder(rig.yaw() - yaw0, 2 * M_PI);
  EXPECT_GT(turned, 0.8 * NavigationTask::kLookStep) << "counter-clockwise, about one step";
  EXPECT_LT(turned, 1.5 * NavigationTask::kLookStep);
  s = rig.run(100);  // 1 s: still in that pause
  EXPECT_EQ(s.w, 0);
  EXPECT_EQ(rig.nav.ended(), MissionEnd::None);
  // Looking around allocates nothing either.
  rig.navAllocations = 0;
  (void)rig.run(400);
  EXPECT_EQ(rig.navAllocations, 0u) << "navigation allocated after warm-up";
}

TEST(NavigationTask, TwoTurnsWithoutAMapEndTheMission) {
  Rig rig(route());
  MissionStatus s{};
  for (int i = 0; i < 300 && rig.nav.ended() == MissionEnd::None; ++i) s = rig.run(100);  // at most 300 s
  EXPECT_EQ(rig.nav.ended(), MissionEnd::TrackingLost);
  s = rig.run(5);
  EXPECT_EQ(s.state, MissionState::Fault);
  EXPECT_EQ(s.w, 0);
  EXPECT_EQ(s.reached, 0);
}

TEST(NavigationTask, AStopRequestEndsARouteAndZeroesTheCommand) {
  Rig rig(route());
  MissionStatus s = rig.run(180);
  ASSERT_DOUBLE_EQ(s.w, NavigationTask::kLookSpeed) << "turning when the stop comes";
  rig.nav.requestStop(MissionEnd::Stopped);
  s = rig.run(5);
  EXPECT_EQ(rig.nav.ended(), MissionEnd::Stopped);
  EXPECT_EQ(s.state, MissionState::Stopped);
  EXPECT_EQ(s.v, 0);
  EXPECT_EQ(s.w, 0);
  rig.nav.requestStop(MissionEnd::TrackingLost);
  (void)rig.run(5);
  EXPECT_EQ(rig.nav.ended(), MissionEnd::Stopped) << "the first end stays";
}

using tasktest::SightRig;

TEST(NavigationTask, WithSightItFollowsTheRouteAndALostViewStartsTheRecovery) {
  auto participant = tasktest::loopback(215);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  SightRig rig(std::move(std::get<dds::Participant>(participant)), {{2.0, 2.0}});  // 1 m ahead of the start
  ASSERT_TRUE(rig.camera && rig.scans && rig.feed.ok());
  ASSERT_TRUE(std::holds_alternative<dds::Writer<dds::LaserScan>>(rig.scanWriter));
  for (int i = 0; i < 20; ++i) (void)rig.step(true);  // drives enabled, tracking initialised on the wall
  ASSERT_EQ(rig.tracking.counters().state.load(), static_cast<int>(slam::TrackingState::Ok));
  EXPECT_DOUBLE_EQ(rig.nav.origin().x, 1.0) << "the base stood at the start when tracking started";
  // Tracking OK, pose and scan fresh: the route follower drives towards the waypoint straight ahead.
  rig.navAllocations = 0;
  MissionStatus s{};
  for (int i = 0; i < 20; ++i) s = rig.step(true);
  EXPECT_EQ(s.state, MissionState::Exploring);
  EXPECT_GT(s.v, 0.05) << "forwards";
  EXPECT_LT(std::abs(s.w), 0.2) << "about straight";
  EXPECT_NEAR(s.base.x, 1.0, 0.05) << "the base in the map, from the SLAM's pose (the view never moves)";
  EXPECT_NEAR(s.base.y, 2.0, 0.05);
  EXPECT_EQ(s.waypoint, 0);
  EXPECT_EQ(rig.navAllocations, 0u) << "navigation allocated while following the route";
  // camera_input's depth obstacles, placed at the pose of their frame: the wall 2 m ahead of the
  // camera, 2.2 m ahead of the base at (1, 2), is in the camera's grid; the lidar saw open space.
  const mapping::LidarGrid& seen = rig.nav.follower()->cameraGrid();
  EXPECT_EQ(seen.stateAt({1.0 + tasktest::kWallZ + 0.2, 2.0}), mapping::Cell::Occupied);
  EXPECT_EQ(seen.stateAt({1.0 + tasktest::kWallZ - 0.5, 2.0}), mapping::Cell::Free);
  EXPECT_EQ(rig.nav.follower()->grid().stateAt({1.0 + tasktest::kWallZ + 0.2, 2.0}), mapping::Cell::Free);
  // The view goes blank: LOST, the recovery turns the base in place (frames still arrive).
  for (int i = 0; i < 20 && s.state != MissionState::Recovering; ++i) s = rig.step(false);
  ASSERT_EQ(s.state, MissionState::Recovering);
  for (int i = 0; i < 10; ++i) s = rig.step(false);
  EXPECT_EQ(s.state, MissionState::Recovering);
  EXPECT_EQ(s.v, 0) << "in place";
  EXPECT_GT(std::abs(s.w), 0.1) << "turning";
  EXPECT_EQ(rig.nav.ended(), MissionEnd::None);
  EXPECT_EQ(rig.navAllocations, 0u) << "navigation allocated in the recovery";
  // The frames stop: the pose goes stale and the base is stopped, still recovering.
  for (int i = 0; i < 10; ++i) {
    rig.nav.run(rt::TaskContext{rig.drives.now(), rig.drives.now()});
    for (int k = 0; k < 5; ++k) rig.drives.cycle();
  }
  ASSERT_TRUE(rig.nav.status(s));
  EXPECT_EQ(s.v, 0);
  EXPECT_EQ(s.w, 0) << "a stale pose: no command";
}

// SPEC section 8: a camera or lidar stream that stops stops the robot within 200 ms of its last
// frame or scan (navigation's zero goes on the bus at motor_control's next cycle, 10 ms later); a
// scan stamped in the future is not fresh; when good data returns the route goes on.
TEST(NavigationTask, AStoppedOrFutureStampedStreamStopsTheBaseWithin200Ms) {
  auto participant = tasktest::loopback(221);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  SightRig rig(std::move(std::get<dds::Participant>(participant)), {{4.0, 2.0}});  // 3 m ahead of the start
  ASSERT_TRUE(rig.camera && rig.scans && rig.feed.ok());
  for (int i = 0; i < 20; ++i) (void)rig.step(true);
  ASSERT_EQ(rig.tracking.counters().state.load(), static_cast<int>(slam::TrackingState::Ok));
  const auto driving = [&] {
    MissionStatus s{};
    for (int i = 0; i < 10; ++i) s = rig.step(true);
    return s.v > 0.05;
  };
  // The time from the stream's last frame or scan to the first zero command.
  const auto timeToStop = [&](bool& stream) {
    const rt::Nanos last = rig.drives.now() - tasktest::ms(50);  // the previous step's
    stream = false;
    double stoppedAfter = -1;
    for (int i = 0; i < 10 && stoppedAfter < 0; ++i) {
      const rt::Nanos now = rig.drives.now();
      const MissionStatus s = rig.step(true);
      if (s.v == 0 && s.w == 0) stoppedAfter = rt::toSeconds(now - last);
    }
    stream = true;
    return stoppedAfter;
  };
  ASSERT_TRUE(driving());
  const double afterScan = timeToStop(rig.scanning);
  EXPECT_GT(afterScan, 0.05) << "a scan 50 ms old is fresh: no stop at the first run without one";
  EXPECT_LE(afterScan, NavigationTask::kStopWithinS - 0.01) << "stopped " << afterScan << " s after the last scan";
  ASSERT_TRUE(driving()) << "the scans are back: the route goes on";
  const double afterFrame = timeToStop(rig.framing);
  EXPECT_GT(afterFrame, 0.05);
  EXPECT_LE(afterFrame, NavigationTask::kStopWithinS - 0.01) << "stopped " << afterFrame << " s after the last frame";
  ASSERT_TRUE(driving());
  std::printf("stopped %.3f s after the last scan, %.3f s after the last frame\n", afterScan, afterFrame);
  // Scans stamped a second ahead of the clock: not fresh, the base stops; right stamps again: it goes.
  rig.scanAhead = rt::fromSeconds(1.0);
  MissionStatus s{};
  for (int i = 0; i < 5; ++i) s = rig.step(true);
  EXPECT_EQ(s.v, 0) << "a scan from the future is not fresh";
  rig.scanAhead = 0;
  // The scan from the future stands until the clock passes it (the right ones are refused as late
  // meanwhile): the base stays stopped, then goes on.
  const std::uint64_t late = rig.scans->outOfOrder();
  for (int i = 0; i < 5; ++i) s = rig.step(true);
  EXPECT_EQ(s.v, 0);
  EXPECT_EQ(rig.scans->outOfOrder(), late + 5);
  for (int i = 0; i < 20; ++i) (void)rig.step(true);
  EXPECT_TRUE(driving());
}

}  // namespace
}  // namespace explorb::app
