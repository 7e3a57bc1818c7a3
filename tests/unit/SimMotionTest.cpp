// Robot motion: limits, exact arcs, rolling as the wheels turned, and collisions that stop the
// footprint outside the walls.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_bridge/simulator/motion/DiffDrive.hpp"
#include "sim_bridge/simulator/world/ProceduralWorld.hpp"
#include "tests/unit/SimTestWorld.hpp"

namespace explorb::sim {
namespace {

using test::room;

TEST(SimMotion, DrivingAtAWallStopsWithTheFootprintOutside) {
  const World w = room();
  const Collider c(w);
  EXPECT_GT(c.segments(), 0u);
  EXPECT_FALSE(c.collides(0, 0, 0.15)) << "the floor slab is below the slicing heights";
  DiffDrive d(c, {}, {0, 0, 0});
  bool bumped = false;
  for (int i = 0; i < 3000; ++i) {  // 30 s at 100 Hz: far more than the 2.85 m to the wall
    d.step(0.2, 0, 0.01);
    bumped = bumped || d.state().bumped;
  }
  EXPECT_TRUE(bumped);
  EXPECT_EQ(d.state().v, 0.0);
  EXPECT_LE(d.state().pose.x, 3.0 - 0.15) << "the footprint never enters the wall";
  EXPECT_GE(d.state().pose.x, 3.0 - 0.15 - 0.003) << "it stops right at the wall, not short of it";
  EXPECT_NEAR(d.state().pose.y, 0.0, 1e-9);
}

TEST(SimMotion, VelocityAndAccelerationLimits) {
  const World w = room();
  const Collider c(w);
  DiffDrive d(c, {}, {0, 0, 0});
  d.step(5.0, 5.0, 0.1);
  EXPECT_NEAR(d.state().v, 0.07, 1e-12) << "0.7 m/s^2 for 0.1 s";
  EXPECT_NEAR(d.state().w, 0.07, 1e-12);
  for (int i = 0; i < 100; ++i) d.step(5.0, 5.0, 0.1);
  EXPECT_NEAR(d.state().v, 0.2, 1e-12);
  EXPECT_NEAR(d.state().w, 0.5, 1e-12);
  // Wheels: v +- w * 0.115 over the 0.035 m wheel radius.
  EXPECT_NEAR(d.rightWheel(), (0.2 + 0.5 * 0.115) / 0.035, 1e-9);
  EXPECT_NEAR(d.leftWheel(), (0.2 - 0.5 * 0.115) / 0.035, 1e-9);
}

TEST(SimMotion, AFullCircleReturnsToTheStart) {
  const World w = room();
  const Collider c(w);
  DriveLimits unlimited;
  unlimited.linearAccel = unlimited.angularAccel = 1e9;
  DiffDrive d(c, unlimited, {0, -0.4, 0});
  const int steps = static_cast<int>(std::lround(2 * M_PI / 0.5 / 0.01));
  for (int i = 0; i < steps; ++i) d.step(0.2, 0.5, 0.01);  // radius 0.4 m around the origin
  EXPECT_NEAR(d.state().pose.x, 0.0, 2e-3);
  EXPECT_NEAR(d.state().pose.y, -0.4, 2e-3);
}

TEST(SimMotion, TurningInPlaceAgainstAWallIsAllowed) {
  const World w = room();
  const Collider c(w);
  DiffDrive d(c, {}, {2.85, 0, 0});  // touching the +x wall
  for (int i = 0; i < 200; ++i) d.step(0.0, 0.5, 0.01);
  EXPECT_GT(d.state().pose.yaw, 0.5);
  EXPECT_DOUBLE_EQ(d.state().pose.x, 2.85);
}

TEST(SimMotion, RollingGoesExactlyWhereTheWheelsTurnedWithNoRampsOfItsOwn) {
  const World w = room();
  const Collider c(w);
  DiffDrive d(c, {}, {0, 0, 0});
  const double half = M_PI * DriveLimits{}.wheelSeparation / 2;  // each wheel's travel for a half turn in place
  for (int i = 0; i < 10; ++i)
    d.roll(-half / 10, half / 10, 0.01);  // in 0.1 s: the base's own ramp would allow 0.2 deg
  EXPECT_NEAR(std::fabs(d.state().pose.yaw), M_PI, 1e-9);
  EXPECT_NEAR(d.state().pose.x, 0.0, 1e-12);
  for (int i = 0; i < 50; ++i) d.roll(0.02, 0.02, 0.01);  // 1 m straight on, at 2 m/s
  EXPECT_NEAR(d.state().pose.x, -1.0, 1e-9);
  EXPECT_NEAR(d.state().pose.y, 0.0, 1e-9);
  EXPECT_NEAR(d.state().v, 2.0, 1e-9);
  // The same motion commanded: the base's limits and ramps hold it back.
  DiffDrive commanded(c, {}, {0, 0, 0});
  for (int i = 0; i < 10; ++i) commanded.step(0, 100 * M_PI, 0.01);
  EXPECT_LT(std::fabs(commanded.state().pose.yaw), 0.01);
}

TEST(SimMotion, ProceduralWorldStartIsFree) {
  const World w = proceduralWorld(1);
  const Collider c(w);
  EXPECT_FALSE(c.collides(0, 0, 0.15));
  EXPECT_GT(c.clearance(0, 0, 5.0), 0.5) << "SPEC: the start is at least 0.5 m from anything";
}

}  // namespace
}  // namespace explorb::sim
