// Tests of firmware_app/{mapping,navigation,mission}: the lidar grid, the planner (a wall with a gap, an enclosed goal,
// clearance, a start inside the inflation, a timing print across the whole grid), the tracker (a path that doubles
// back, the safety stop) and the route follower closed-loop in a synthetic room with a lidar simulated by casting rays
// against its walls, with no allocation in update() after the first call.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "firmware_app/mapping/DepthScan.hpp"
#include "firmware_app/navigation/GridPlanner.hpp"
#include "firmware_app/mapping/LidarGrid.hpp"
#include "firmware_app/navigation/Path.hpp"
#include "firmware_app/navigation/PathTracker.hpp"
#include "firmware_app/navigation/Recovery.hpp"
#include "firmware_app/mission/RouteFollower.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::mission {
namespace {

using namespace explorb::mapping;     // NOLINT(google-build-using-namespace): the vocabulary under test
using namespace explorb::navigation;  // NOLINT(google-build-using-namespace)

constexpr double kInf = std::numeric_limits<double>::infinity();

double distance(Point a, Point b) { return std::hypot(b.x - a.x, b.y - a.y); }

// CPU time of this thread, ms: on a loaded machine much steadier than the wall clock.
double threadMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// --- a synthetic world: walls as segments, a lidar that casts rays against them -----------------

struct Segment {
  Point a, b;
};

double distanceToSegment(Point p, const Segment& s) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return distance(p, {s.a.x + t * dx, s.a.y + t * dy});
}

struct World {
  std::vector<Segment> walls;

  [[nodiscard]] double clearance(Point p) const {
    double best = kInf;
    for (const Segment& s : walls) best = std::min(best, distanceToSegment(p, s));
    return best;
  }
  // Distance along the ray from `o` at `angle` to the first wall, or infinity.
  [[nodiscard]] double cast(Point o, double angle) const {
    const double dx = std::cos(angle), dy = std::sin(angle);
    double best = kInf;
    for (const Segment& s : walls) {
      const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
      const double den = dx * ey - dy * ex;
      if (std::fabs(den) < 1e-12) continue;
      const double wx = s.a.x - o.x, wy = s.a.y - o.y;
      const double t = (wx * ey - wy * ex) / den;  // along the ray
      const double u = (wx * dy - wy * dx) / den;  // along the segment
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    return best;
  }
};

// A 360-beam lidar at the base centre; returns beyond rangeMax read as inf (no return).
struct Lidar {
  int beams{360};
  double rangeMin{0.05}, rangeMax{5.0};
  std::vector<float> ranges = std::vector<float>(static_cast<std::size_t>(beams));

  Scan scan(const World& w, const Pose2& pose) {
    const double inc = 2 * M_PI / beams;
    for (int i = 0; i < beams; ++i) {
      const double r = w.cast({pose.x, pose.y}, pose.yaw - M_PI + i * inc);
      ranges[static_cast<std::size_t>(i)] =
          r < rangeMax ? static_cast<float>(r) : std::numeric_limits<float>::infinity();
    }
    return {-M_PI, inc, rangeMin, rangeMax, ranges.data(), beams};
  }
};

// A 6 m x 6 m room centred on the origin, split by a wall at x = 0 with a 1 m doorway at y 0.4..1.4.
World roomWithDoorway() {
  World w;
  w.walls = {{{-3, -3}, {3, -3}}, {{3, -3}, {3, 3}},   {{3, 3}, {-3, 3}},
             {{-3, 3}, {-3, -3}}, {{0, -3}, {0, 0.4}}, {{0, 1.4}, {0, 3}}};
  return w;
}

// Unicycle integration of `cmd` over dt in 10 substeps; returns the lowest clearance on the way.
double move(Pose2& p, Velocity cmd, double dt, const World& w) {
  double lowest = kInf;
  constexpr int kSub = 10;
  for (int k = 0; k < kSub; ++k) {
    p.x += cmd.v * std::cos(p.yaw) * dt / kSub;
    p.y += cmd.v * std::sin(p.yaw) * dt / kSub;
    p.yaw += cmd.w * dt / kSub;
    lowest = std::min(lowest, w.clearance({p.x, p.y}));
  }
  return lowest;
}

// --- LidarGrid ---------------------------------------------------------------------------------

TEST(LidarGrid, BeamFreesItsWayMarksItsEndAndLeavesWhatIsBehindUnknown) {
  LidarGrid grid;
  EXPECT_EQ(grid.cells(), 800);
  const float ranges[2] = {2.0F, std::numeric_limits<float>::infinity()};
  const Scan scan{0.0, M_PI / 2, 0.05, 8.0, ranges, 2};  // one beam along +x hitting at 2 m, one along +y: no return
  const Pose2 robot{0.02, 0.02, 0.0};
  const test::AllocationScope scope;
  for (int i = 0; i < 3; ++i) grid.integrate(robot, scan);
  EXPECT_EQ(scope.count(), 0u);
  for (const double x : {0.3, 1.0, 1.9}) EXPECT_EQ(grid.stateAt({x, 0.02}), Cell::Free) << x;
  EXPECT_EQ(grid.stateAt({2.03, 0.02}), Cell::Occupied);
  EXPECT_EQ(grid.stateAt({2.3, 0.02}), Cell::Unknown);  // behind the hit
  EXPECT_EQ(grid.stateAt({1.0, 0.5}), Cell::Unknown);   // beside the beam
  // The beam with no return clears up to the 4 m cap and marks nothing.
  EXPECT_EQ(grid.stateAt({0.02, 3.9}), Cell::Free);
  EXPECT_EQ(grid.stateAt({0.02, 4.2}), Cell::Unknown);
  int occupied = 0;
  for (int iy = 0; iy < grid.cells(); ++iy) {
    for (int ix = 0; ix < grid.cells(); ++ix) occupied += grid.occupied(ix, iy) ? 1 : 0;
  }
  EXPECT_EQ(occupied, 1);
}

TEST(LidarGrid, ABlindRadiusKeepsWhatTheSensorSawNearTheRobot) {
  GridOptions o;
  o.blindRadius = 0.75;
  LidarGrid grid(o);
  const float far[1] = {2.5F}, near[1] = {0.5F};
  const Scan seenFar{0.0, 0.0, 0.05, 8.0, far, 1}, seenNear{0.0, 0.0, 0.05, 8.0, near, 1};
  grid.integrate({0.0, 0.02, 0.0}, seenNear);  // from 0.5 m: a hit, nothing cleared before it
  grid.integrate({0.0, 0.02, 0.0}, seenNear);
  EXPECT_EQ(grid.stateAt({0.51, 0.02}), Cell::Occupied);
  EXPECT_EQ(grid.stateAt({0.25, 0.02}), Cell::Unknown);
  for (int i = 0; i < 10; ++i) grid.integrate({0.0, 0.02, 0.0}, seenFar);  // the obstacle within 0.75 m stays
  EXPECT_EQ(grid.stateAt({0.51, 0.02}), Cell::Occupied);
  EXPECT_EQ(grid.stateAt({1.5, 0.02}), Cell::Free);
  for (int i = 0; i < 10; ++i) grid.integrate({-1.0, 0.02, 0.0}, seenFar);  // seen through from 1.5 m: cleared
  EXPECT_EQ(grid.stateAt({0.51, 0.02}), Cell::Free);
}

TEST(LidarGrid, RotatedRobotAndBeamsLeavingTheGrid) {
  GridOptions o;
  o.sizeM = 4.0;
  LidarGrid grid(o);
  const float ranges[1] = {10.0F};  // hits outside the 4 m grid: cut at its edge
  const Scan scan{0.0, 0.0, 0.05, 20.0, ranges, 1};
  grid.integrate({0.0, 0.0, M_PI / 2}, scan);
  grid.integrate({0.0, 0.0, M_PI / 2}, scan);
  EXPECT_EQ(grid.stateAt({0.02, 1.9}), Cell::Free);  // +y: the yaw turned the beam
  EXPECT_EQ(grid.stateAt({1.9, 0.02}), Cell::Unknown);
  grid.integrate({5.0, 0.0, 0.0}, scan);  // a robot outside the grid adds nothing
}

// --- GridPlanner -------------------------------------------------------------------------------

// A wall along x = `x` over the whole grid's height, open for y in (gapLow, gapHigh).
void wall(LidarGrid& grid, double x, double gapLow, double gapHigh) {
  for (double y = -20.0; y < 20.0; y += 0.025) {
    if (y <= gapLow || y >= gapHigh) grid.setOccupied({x, y});
  }
}

// The lowest distance from the path's polyline (sampled every 2 cm) to the segments.
double pathClearance(const Path& path, const std::vector<Segment>& walls) {
  World w{walls};
  double lowest = kInf;
  for (int i = 1; i < path.size(); ++i) {
    const double len = distance(path[i - 1], path[i]);
    for (double s = 0; s <= len; s += 0.02) {
      const double t = len > 0 ? s / len : 0;
      lowest = std::min(lowest, w.clearance({path[i - 1].x + t * (path[i].x - path[i - 1].x),
                                             path[i - 1].y + t * (path[i].y - path[i - 1].y)}));
    }
  }
  return lowest;
}

TEST(GridPlanner, GoesThroughTheGapInAWallAndKeepsToItsMiddle) {
  LidarGrid grid;
  wall(grid, 0.0, 1.0, 2.0);
  GridPlanner planner(grid);
  Path path;
  ASSERT_EQ(planner.plan({-3.0, 0.0}, {3.0, 0.0}, path), PlanStatus::Ok);
  ASSERT_GE(path.size(), 3);
  EXPECT_EQ(path.front().x, -3.0);
  EXPECT_EQ(path.back().x, 3.0);
  for (int i = 1; i < path.size(); ++i) EXPECT_LT(distance(path[i - 1], path[i]), 0.3) << i;  // ~0.2 m apart
  // Where it crosses the wall: in the gap, near its middle (the comfort cost).
  double crossing = kInf;
  for (int i = 1; i < path.size(); ++i) {
    if (path[i - 1].x < 0 && path[i].x >= 0) crossing = path[i].y;
  }
  EXPECT_NEAR(crossing, 1.5, 0.15);
  const std::vector<Segment> walls = {{{0, -20}, {0, 1.0}}, {{0, 2.0}, {0, 20}}};
  EXPECT_GE(pathClearance(path, walls), 0.15 + 0.05 - 0.03);  // the hard limit, less the discretisation
  EXPECT_LT(path.length(), 8.0);
}

TEST(GridPlanner, ReportsNoPathGoalOccupiedAndOutOfGrid) {
  LidarGrid grid;
  for (double t = -1.0; t <= 1.0; t += 0.025) {  // a 2 m box around (5, 0)
    grid.setOccupied({5.0 + t, -1.0});
    grid.setOccupied({5.0 + t, 1.0});
    grid.setOccupied({4.0, t});
    grid.setOccupied({6.0, t});
  }
  GridPlanner planner(grid);
  Path path;
  EXPECT_EQ(planner.plan({0.0, 0.0}, {5.0, 0.0}, path), PlanStatus::NoPath);
  EXPECT_TRUE(path.empty());
  EXPECT_EQ(planner.plan({0.0, 0.0}, {4.0, 0.5}, path), PlanStatus::GoalOccupied);
  EXPECT_EQ(planner.plan({0.0, 0.0}, {4.1, 0.5}, path), PlanStatus::GoalOccupied);  // within the inflation
  EXPECT_EQ(planner.plan({0.0, 0.0}, {25.0, 0.0}, path), PlanStatus::OutOfGrid);
  EXPECT_EQ(planner.plan({0.0, 0.0}, {7.0, 0.0}, path), PlanStatus::Ok);  // around the box
  Point nudged;
  ASSERT_TRUE(planner.nearestSafe({4.0, 0.0}, 0.5, nudged));
  EXPECT_GE(planner.clearance(nudged), planner.hardLimit());
  EXPECT_LE(distance(nudged, {4.0, 0.0}), 0.5);
  EXPECT_FALSE(planner.nearestSafe({4.0, 0.0}, 0.1, nudged));
}

TEST(GridPlanner, AStartInsideTheInflationMayLeaveIt) {
  LidarGrid grid;
  wall(grid, 0.0, 30.0, 30.0);  // no gap
  GridPlanner planner(grid);
  Path path;
  const Point start{-0.12, 0.0};  // 0.12 m from the wall: inside the 0.2 m hard limit
  EXPECT_FALSE(planner.safe(start));
  ASSERT_EQ(planner.plan(start, {-2.0, 1.0}, path), PlanStatus::Ok);
  EXPECT_EQ(planner.plan(start, {2.0, 0.0}, path), PlanStatus::NoPath);         // but not through the wall
  EXPECT_EQ(planner.plan({-0.01, 0.0}, {2.0, 0.0}, path), PlanStatus::NoPath);  // not even from inside it
}

TEST(GridPlanner, PlansAcrossTheWholeGridWithoutAllocating) {
  LidarGrid grid;
  // A serpentine: seven walls across the grid, open alternately at the top and at the bottom.
  for (int k = 0; k < 7; ++k) {
    const double x = -15.0 + 5.0 * k;
    if (k % 2 == 0)
      wall(grid, x, 17.0, 30.0);
    else
      wall(grid, x, -30.0, -17.0);
  }
  GridPlanner planner(grid);
  planner.refresh();
  Path path;
  // Thread CPU time, best and worst of 5 (the machine is shared: the best is the algorithm's cost).
  auto timed = [&](Point a, Point b, PlanStatus expect, const char* what) {
    double best = kInf, worst = 0;
    for (int i = 0; i < 5; ++i) {
      const double t0 = threadMs();
      const test::AllocationScope scope;
      const PlanStatus s = planner.plan(a, b, path);
      const double ms = threadMs() - t0;
      EXPECT_EQ(s, expect) << what;
      EXPECT_EQ(scope.count(), 0u) << what;
      best = std::min(best, ms);
      worst = std::max(worst, ms);
    }
    std::printf("  plan %-28s %-8s %6.2f ms CPU (worst of 5 %6.2f), %6d cells expanded, %4d points, %6.1f m\n", what,
                toString(expect), best, worst, planner.expanded(), path.size(), path.length());
  };
  timed({-19.0, -19.0}, {19.0, 19.0}, PlanStatus::Ok, "serpentine, corner to corner");
  timed({-19.0, -19.0}, {-16.0, 19.0}, PlanStatus::Ok, "first lane, bottom to top");
  LidarGrid open;
  GridPlanner openPlanner(open);
  const double t0 = threadMs();
  EXPECT_EQ(openPlanner.plan({-19.5, -19.5}, {19.5, 19.5}, path), PlanStatus::Ok);
  std::printf("  plan %-28s %-8s %6.2f ms CPU including its first refresh, %d cells expanded\n", "open grid, diagonal",
              "ok", threadMs() - t0, openPlanner.expanded());
  // An enclosed goal: the search floods all it can reach before saying NoPath.
  for (double t = -0.5; t <= 0.5; t += 0.025) {
    grid.setOccupied({18.0 + t, 17.5});
    grid.setOccupied({18.0 + t, 18.5});
    grid.setOccupied({17.5, 18.0 + t});
    grid.setOccupied({18.5, 18.0 + t});
  }
  const double t1 = threadMs();
  planner.refresh();  // done by the first plan() after a change of the grid, i.e. once per replan
  std::printf("  refresh (obstacles, distance transform): %6.2f ms CPU\n", threadMs() - t1);
  timed({-19.0, -19.0}, {18.0, 18.0}, PlanStatus::NoPath, "serpentine, goal enclosed");
}

// --- PathTracker -------------------------------------------------------------------------------

Path polyline(std::initializer_list<Point> corners, double spacing = 0.2) {
  Path p;
  const Point* prev = nullptr;
  for (const Point& c : corners) {
    if (prev != nullptr) {
      const double len = distance(*prev, c);
      const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
      for (int i = 1; i <= n; ++i) {
        EXPECT_TRUE(p.push({prev->x + (c.x - prev->x) * i / n, prev->y + (c.y - prev->y) * i / n}));
      }
    } else {
      EXPECT_TRUE(p.push(c));
    }
    prev = &c;
  }
  return p;
}

// Out 2 m and back: along the same line, and back 10 cm beside it with the robot starting 6 cm off
// the way out (nearer the way back: a nearest-point search takes the way back and is done at once).
TEST(PathTracker, FollowsAPathThatDoublesBackWithoutJumpingOrStalling) {
  for (const double back : {0.0, 0.1}) {
    const Path path = polyline({{0, 0}, {2.0, 0}, {2.0, back}, {0, back}});
    PathTracker tracker;
    tracker.setPath(path);
    Pose2 pose{0.0, 0.06, 0.0};
    const World none;
    double farthest = 0, lastProgress = 0, biggestStep = 0, t = 0;
    for (; t < 60 && !tracker.done(); t += 0.1) {
      const Velocity cmd = tracker.update(pose, nullptr, 0.1);
      EXPECT_GE(tracker.progress(), lastProgress);
      biggestStep = std::max(biggestStep, tracker.progress() - lastProgress);
      lastProgress = tracker.progress();
      EXPECT_LE(cmd.v, 0.2 + 1e-9);
      EXPECT_LE(std::fabs(cmd.w), 0.5 + 1e-9);
      (void)move(pose, cmd, 0.1, none);
      farthest = std::max(farthest, pose.x);
    }
    EXPECT_TRUE(tracker.done()) << "back " << back << ": stalled at (" << pose.x << ", " << pose.y << "), progress "
                                << tracker.progress() << " of " << tracker.length();
    EXPECT_GT(farthest, 1.88) << "back " << back << ": turned before the end of the way out";
    EXPECT_LT(distance({pose.x, pose.y}, path.back()), 0.28);
    // One step passes the cusp (within cuspTolerance of it, plus the 10 cm jog); a jump to the way
    // back would be metres.
    EXPECT_LT(biggestStep, 0.35) << "back " << back << ": the progress jumped";
    EXPECT_LT(t, 45.0) << "back " << back;
  }
}

TEST(PathTracker, RampsAndLimits) {
  PathTracker tracker;
  tracker.setPath(polyline({{0, 0}, {5, 0}}));
  Pose2 pose{};
  const World none;
  double lastV = 0;
  for (int i = 0; i < 30; ++i) {
    const Velocity cmd = tracker.update(pose, nullptr, 0.1);
    EXPECT_LE(cmd.v - lastV, 0.07 + 1e-9);
    lastV = cmd.v;
    (void)move(pose, cmd, 0.1, none);
  }
  EXPECT_NEAR(lastV, 0.2, 1e-9);
  // A goal behind: turns in place, the speed ramped down, never backwards.
  tracker.setPath(polyline({{pose.x, pose.y}, {pose.x - 2, pose.y}}));
  const Velocity first = tracker.update(pose, nullptr, 0.1);
  EXPECT_NEAR(first.v, 0.2 - 0.07, 1e-9);
  for (int i = 0; i < 5; ++i) (void)tracker.update(pose, nullptr, 0.1);
  EXPECT_EQ(tracker.last().v, 0.0);
  EXPECT_NEAR(std::fabs(tracker.last().w), 0.42, 1e-9);  // ramping at 0.7 rad/s^2
}

TEST(PathTracker, StopsForwardMotionInFrontOfAnObstacle) {
  std::vector<float> ranges(360, std::numeric_limits<float>::infinity());
  const Scan scan{-M_PI, 2 * M_PI / 360, 0.05, 8.0, ranges.data(), 360};
  auto at = [&](double angle) -> float& {
    return ranges[static_cast<std::size_t>(std::lround((angle + M_PI) / (2 * M_PI / 360))) % 360];
  };
  const Path ahead = polyline({{0, 0}, {3, 0}});
  PathTracker tracker;
  tracker.setPath(ahead);
  at(0.0) = 0.25F;  // dead ahead, inside footprint + stop distance
  Velocity cmd = tracker.update({}, &scan, 0.1);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_TRUE(tracker.blocked());
  at(0.0) = kInf;
  at(M_PI / 2) = 0.2F;  // beside the robot: not in the way
  cmd = tracker.update({}, &scan, 0.1);
  EXPECT_GT(cmd.v, 0.0);
  EXPECT_FALSE(tracker.blocked());
  // 0.29 m ahead: clear from rest, but not at full speed (braking distance 0.2^2 / 1.4 = 0.029 m).
  at(M_PI / 2) = kInf;
  at(0.3) = 0.29F;
  tracker.stop();
  tracker.setPath(ahead);
  EXPECT_GT(tracker.update({}, &scan, 0.1).v, 0.0);
  at(0.3) = kInf;
  for (int i = 0; i < 5; ++i) (void)tracker.update({}, &scan, 0.1);
  EXPECT_NEAR(tracker.last().v, 0.2, 1e-9);
  at(0.3) = 0.29F;
  EXPECT_EQ(tracker.update({}, &scan, 0.1).v, 0.0);
  EXPECT_TRUE(tracker.blocked());
  // Blocked ahead but the path turns away: turning in place stays allowed.
  at(0.0) = 0.2F;
  tracker.setPath(polyline({{0, 0}, {0, 2}}));
  cmd = tracker.update({}, &scan, 0.1);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_GT(cmd.w, 0.0);
}

// --- RouteFollower -----------------------------------------------------------------------------

struct DriveResult {
  bool done{false};
  double t{0};
  double lowestClearance{kInf};
  std::uint64_t allocations{0};  // in update() after the first call
  int updates{0};
  double slowestMs{0};  // thread CPU time of the slowest update()
};

// The depth camera's virtual scan of `high`: obstacles above the lidar's plane, seen over the
// camera's field of view between its blind 0.75 m and 3 m (a stand-in for mapping/DepthScan on images).
struct DepthCameraStandIn {
  DepthScan out;
  const DepthScan& scan(const World& high, const Pose2& pose) {
    for (int i = 0; i < DepthScan::kBeams; ++i) {
      const double r = high.cast({pose.x, pose.y}, pose.yaw + DepthScan::kAngleMin + i * DepthScan::kAngleIncrement);
      out.ranges[static_cast<std::size_t>(i)] = r > 0.75 && r < 3.0 ? static_cast<float>(r) : 0.0F;
    }
    return out;
  }
};

// `high`: obstacles the lidar does not see (its beams pass under them); `camera`: the follower is
// given the depth camera's view of them.
DriveResult drive(RouteFollower& follower, const World& world, Pose2 pose, double limit_s, const World& high = {},
                  bool camera = false) {
  Lidar lidar;
  DepthCameraStandIn depth;
  DriveResult run;
  for (; run.t < limit_s; run.t += 0.1) {
    const Scan scan = lidar.scan(world, pose);
    const Scan obstacles = depth.scan(high, pose).view();
    Velocity cmd;
    {
      const double t0 = threadMs();
      const test::AllocationScope scope;
      if (camera) follower.addObstacles(pose, obstacles);
      cmd = follower.update(run.t, pose, &scan);
      if (run.updates++ > 0) run.allocations += scope.count();
      run.slowestMs = std::max(run.slowestMs, threadMs() - t0);
    }
    if (follower.state() == RouteFollower::State::Done) {
      EXPECT_EQ(cmd.v, 0.0);
      EXPECT_EQ(cmd.w, 0.0);
      run.done = true;
      break;
    }
    const Pose2 from = pose;
    run.lowestClearance = std::min(run.lowestClearance, move(pose, cmd, 0.1, world));
    Pose2 again = from;
    if (!high.walls.empty()) run.lowestClearance = std::min(run.lowestClearance, move(again, cmd, 0.1, high));
  }
  return run;
}

TEST(RouteFollower, VisitsWaypointsOnBothSidesOfAWallThroughItsDoorway) {
  const World world = roomWithDoorway();
  RouteFollower follower({{2.0, -2.0}, {-2.0, 2.0}, {2.0, 2.0}});
  const DriveResult run = drive(follower, world, {-2.0, -2.0, 0.0}, 400.0);
  std::printf(
      "  route of 3 waypoints: %.1f s, %d replans, %.1f s blocked, lowest clearance %.3f m, slowest update %.2f ms "
      "CPU\n",
      run.t, follower.counters().replans, follower.counters().blocked_s, run.lowestClearance, run.slowestMs);
  EXPECT_TRUE(run.done) << "at waypoint " << follower.currentWaypoint() << " after " << run.t << " s";
  EXPECT_EQ(follower.reached(), 3);
  EXPECT_EQ(follower.skipped(), 0);
  EXPECT_GT(run.lowestClearance, 0.15);
  EXPECT_EQ(run.allocations, 0u);
  EXPECT_GT(follower.counters().replans, 3);
  Event e;
  int reached = 0;
  while (follower.nextEvent(e)) {
    if (e.kind == EventKind::Reached) {
      EXPECT_EQ(e.waypoint, reached++);
    }
  }
  EXPECT_EQ(reached, 3);
  EXPECT_EQ(e.kind, EventKind::Done);
  EXPECT_EQ(follower.currentWaypoint(), 3);
  EXPECT_EQ(follower.update(run.t + 1, Pose2{}, nullptr).v, 0.0);
}

TEST(RouteFollower, KeepsClearOfAnObstacleOnlyTheDepthCameraSees) {
  // A bench across the open half of the room, its seat above the lidar's plane: the lidar's beams
  // pass under it (and clear its cells in the lidar's grid every scan).
  const World world = roomWithDoorway();
  World bench;
  bench.walls = {
      {{1.5, -2.0}, {1.5, 1.0}}, {{1.5, 1.0}, {1.8, 1.0}}, {{1.8, 1.0}, {1.8, -2.0}}, {{1.8, -2.0}, {1.5, -2.0}}};
  for (const bool camera : {false, true}) {
    RouteFollower follower({{2.6, -0.5}, {0.7, -0.5}});
    const DriveResult run = drive(follower, world, {0.7, -0.5, 0.0}, 200.0, bench, camera);
    std::printf("  camera %s: %.1f s, lowest clearance %.3f m\n", camera ? "on " : "off", run.t, run.lowestClearance);
    if (!camera) {
      EXPECT_LT(run.lowestClearance, 0.1) << "the control: on the lidar alone the robot drives into the bench";
      continue;
    }
    EXPECT_TRUE(run.done);
    EXPECT_EQ(follower.reached(), 2);
    EXPECT_GT(run.lowestClearance, 0.15);
    EXPECT_EQ(run.allocations, 0u);
    EXPECT_EQ(follower.grid().stateAt({1.5, -0.5}), Cell::Free) << "the lidar saw nothing there";
    EXPECT_EQ(follower.cameraGrid().stateAt({1.5, -0.5}), Cell::Occupied);
  }
}

TEST(RouteFollower, ADetourGoesThroughTheDoorwayAndTheRouteResumesUntouched) {
  // The recovery's detour: from the left half to a point in the right half, then the route.
  const World world = roomWithDoorway();
  RouteFollower follower({{-2.0, -2.0}});
  Lidar lidar;
  Pose2 pose{-2.0, 1.5, 0.0};
  bool arrived = false;
  double t = 0, lowest = kInf;
  for (; t < 120 && !arrived; t += 0.1) {
    const Scan scan = lidar.scan(world, pose);
    const Velocity cmd = follower.driveTo(t, pose, scan, {2.0, 1.0}, arrived);
    if (arrived) {
      EXPECT_EQ(cmd.v, 0.0);
      break;
    }
    lowest = std::min(lowest, move(pose, cmd, 0.1, world));
  }
  ASSERT_TRUE(arrived) << "at (" << pose.x << ", " << pose.y << ") after " << t << " s";
  EXPECT_GT(pose.x, 1.5);
  EXPECT_GT(lowest, 0.15);
  EXPECT_EQ(follower.reached() + follower.skipped(), 0) << "a detour reaches or skips no waypoint";
  Event e;
  EXPECT_FALSE(follower.nextEvent(e));
  const DriveResult run = drive(follower, world, pose, 200.0);  // back through the doorway to the waypoint
  EXPECT_TRUE(run.done);
  EXPECT_EQ(follower.reached(), 1);
}

TEST(RouteFollower, NudgesAnOccupiedWaypointAndSkipsUnreachableOnes) {
  World world = roomWithDoorway();
  // A closed 1.2 m box around (-1.5, -1.5) in the left half.
  world.walls.push_back({{-2.1, -2.1}, {-0.9, -2.1}});
  world.walls.push_back({{-0.9, -2.1}, {-0.9, -0.9}});
  world.walls.push_back({{-0.9, -0.9}, {-2.1, -0.9}});
  world.walls.push_back({{-2.1, -0.9}, {-2.1, -2.1}});
  RouteFollowerOptions o;
  o.waypointTimeout = 120.0;
  RouteFollower follower({{-2.9, 1.0}, {-1.5, -1.5}, {50.0, 0.0}, {-2.0, 2.0}}, o);
  const DriveResult run = drive(follower, world, {-2.0, 0.5, 0.0}, 400.0);
  EXPECT_TRUE(run.done);
  EXPECT_GT(run.lowestClearance, 0.15);
  EXPECT_EQ(follower.reached(), 2);
  EXPECT_EQ(follower.skipped(), 2);
  std::vector<Event> events;
  Event e;
  while (follower.nextEvent(e)) events.push_back(e);
  auto has = [&](EventKind k, int waypoint, SkipReason r) {
    return std::any_of(events.begin(), events.end(),
                       [&](const Event& x) { return x.kind == k && x.waypoint == waypoint && x.reason == r; });
  };
  EXPECT_TRUE(has(EventKind::Nudged, 0, SkipReason::None));  // on the wall at x = -3
  EXPECT_TRUE(has(EventKind::Reached, 0, SkipReason::None));
  EXPECT_TRUE(has(EventKind::Skipped, 1, SkipReason::NoPath));  // inside the box
  EXPECT_TRUE(has(EventKind::Skipped, 2, SkipReason::OutOfGrid));
  EXPECT_TRUE(has(EventKind::Reached, 3, SkipReason::None));
  for (const Event& x : events)
    std::printf("  t %6.1f  %-8s waypoint %d  %s\n", x.t_s, toString(x.kind), x.waypoint, toString(x.reason));
}

TEST(RouteFollower, HoldsStillWithoutPoseOrScanAndGivesUpOnTimeout) {
  const World world = roomWithDoorway();
  Lidar lidar;
  RouteFollowerOptions o;
  o.waypointTimeout = 5.0;
  RouteFollower follower({{2.0, -2.0}}, o);
  Pose2 pose{-2.0, -2.0, 0.0};
  Scan scan = lidar.scan(world, pose);
  EXPECT_EQ(follower.update(0.0, pose, nullptr).v, 0.0);
  EXPECT_EQ(follower.update(0.1, static_cast<const Pose2*>(nullptr), &scan).v, 0.0);
  double t = 0.2;
  Velocity cmd;
  for (; t < 3.0; t += 0.1) {
    scan = lidar.scan(world, pose);
    cmd = follower.update(t, pose, &scan);
    (void)move(pose, cmd, 0.1, world);
  }
  EXPECT_GT(cmd.v, 0.0);
  EXPECT_LT(follower.distanceToWaypoint(), 4.0);
  EXPECT_EQ(follower.update(t, pose, nullptr).v, 0.0);  // the scan went missing
  t += 0.1;
  for (; t < 10.0 && follower.state() != RouteFollower::State::Done; t += 0.1) {
    scan = lidar.scan(world, pose);
    (void)follower.update(t, pose, &scan);  // the robot does not move: the waypoint times out
  }
  EXPECT_EQ(follower.state(), RouteFollower::State::Done);
  EXPECT_EQ(follower.skipped(), 1);
  Event e;
  ASSERT_TRUE(follower.nextEvent(e));
  EXPECT_EQ(e.kind, EventKind::Skipped);
  EXPECT_EQ(e.reason, SkipReason::Timeout);
}

// The recovery's half turn, from `w` (the last command when tracking was lost), with no keyframe
// to drive to: the headings it turned through and what came after it.
struct HalfTurn {
  std::vector<double> w;  // commanded per step while turning
  Recovery::Phase after{Recovery::Phase::Turn};
  double waitedUntilFailed{0};
};
HalfTurn halfTurn(double w) {
  const World world = roomWithDoorway();
  RouteFollower follower({{-2.0, -2.0}});
  Lidar lidar;
  Recovery recovery(RecoveryOptions{.wait = 10});
  Pose2 pose{-2.0, 1.5, 3.0};
  double t = 0;
  recovery.start(t, pose.yaw, w);
  HalfTurn out;
  for (; t < 60 && recovery.phase() == Recovery::Phase::Turn; t += 0.1) {
    const Scan scan = lidar.scan(world, pose);
    const Velocity cmd = recovery.step(t, pose.yaw, pose, nullptr, &scan, follower);
    if (recovery.phase() == Recovery::Phase::Turn) out.w.push_back(cmd.w);
    (void)move(pose, cmd, 0.1, world);
  }
  out.after = recovery.phase();
  const double waitFrom = t;
  for (; t < 100 && !recovery.failed(); t += 0.1) {
    const Scan scan = lidar.scan(world, pose);
    EXPECT_EQ(recovery.step(t, pose.yaw, pose, nullptr, &scan, follower).w, 0.0);
  }
  out.waitedUntilFailed = t - waitFrom;
  return out;
}

TEST(Recovery, TheHalfTurnGoesOnInTheDirectionTheRobotWasTurningThenItWaitsThenItHasFailed) {
  for (const double w : {-0.3, 0.2, 0.0}) {
    const HalfTurn h = halfTurn(w);
    ASSERT_FALSE(h.w.empty()) << w;
    const double expected = w < 0 ? -0.4 : 0.4;  // straight on: counter-clockwise
    for (double c : h.w) ASSERT_EQ(c, expected) << "from w " << w;
    // Half a turn at 0.4 rad/s, within a step.
    EXPECT_NEAR(static_cast<double>(h.w.size()) * 0.1 * 0.4, M_PI, 0.05) << w;
    EXPECT_EQ(h.after, Recovery::Phase::Wait) << "no keyframe: nothing to drive to";
    EXPECT_NEAR(h.waitedUntilFailed, 10, 0.25) << w;
  }
}

TEST(Recovery, AfterTheTurnItDrivesToTheKeyframeThroughTheDoorwayAndFacesItsHeading) {
  const World world = roomWithDoorway();
  RouteFollower follower({{-2.0, -2.0}});
  Lidar lidar;
  Recovery recovery;
  Pose2 pose{-2.0, 1.5, 0.0};
  const Pose2 keyframe{2.0, 1.0, -1.2};
  double t = 0, lowest = kInf;
  recovery.start(t, pose.yaw, 0.0);
  for (; t < 120 && recovery.phase() != Recovery::Phase::Wait; t += 0.1) {
    const Scan scan = lidar.scan(world, pose);
    lowest = std::min(lowest, move(pose, recovery.step(t, pose.yaw, pose, &keyframe, &scan, follower), 0.1, world));
  }
  ASSERT_EQ(recovery.phase(), Recovery::Phase::Wait) << "at (" << pose.x << ", " << pose.y << ") after " << t << " s";
  EXPECT_LT(std::hypot(pose.x - keyframe.x, pose.y - keyframe.y), 0.35);
  EXPECT_LT(std::abs(std::remainder(pose.yaw - keyframe.yaw, 2 * M_PI)), 0.1);
  EXPECT_GT(lowest, 0.15);
  EXPECT_FALSE(recovery.failed());
  EXPECT_EQ(follower.reached() + follower.skipped(), 0) << "the route's waypoint untouched";
}

}  // namespace
}  // namespace explorb::mission
