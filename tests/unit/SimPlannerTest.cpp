// Scripted drives: planned paths keep the footprint clear of the walls and find the way round a
// partition; the follower brings the simulated base to the goal without a bump; waypoint files
// parse, and bad ones are refused with the file and line named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim_bridge/simulator/motion/DiffDrive.hpp"
#include "sim_bridge/simulator/motion/PathFollower.hpp"
#include "sim_bridge/simulator/motion/PathPlanner.hpp"
#include "sim_bridge/simulator/app/Waypoints.hpp"
#include "tests/unit/SimTestWorld.hpp"

namespace explorb::sim {
namespace {

const std::vector<float> kHeights = {0.05F, 0.15F, 0.25F, 0.35F, 0.45F};

PathPlanner plannerFor(const World& w) { return PathPlanner(rasteriseCollision(w, kHeights, 0.05F)); }

double length(const std::vector<Point2>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return l;
}

TEST(SimPlanner, PathGoesRoundThePartitionAndStaysClear) {
  const World w = test::roomWithPartition();
  const PathPlanner planner = plannerFor(w);
  const auto path = planner.plan({-1.5, -1.0}, {1.5, -1.0});
  ASSERT_TRUE(path.has_value());
  // Through the gap at y in [1, 2]: the path must climb above y = 1.
  double maxY = -10;
  for (const Point2& p : *path) maxY = std::max(maxY, p.y);
  EXPECT_GT(maxY, 1.0);
  EXPECT_GT(length(*path), 2 * 2.0 + 1.0) << "at least up to the gap and back down";
  // Every point along every segment keeps the footprint (0.15 m) off the walls.
  for (std::size_t i = 1; i < path->size(); ++i) {
    const Point2 a = (*path)[i - 1], b = (*path)[i];
    for (int k = 0; k <= 50; ++k) {
      const double t = k / 50.0;
      EXPECT_GE(planner.clearance({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}), 0.15)
          << "segment " << i << " t " << t;
    }
  }
}

TEST(SimPlanner, UnreachableOrUnsafeGoalsAreRefused) {
  const World w = test::room();
  const PathPlanner planner = plannerFor(w);
  EXPECT_FALSE(planner.plan({0, 0}, {2.95, 0}).has_value()) << "goal inside the footprint's reach of the wall";
  EXPECT_FALSE(planner.plan({0, 0}, {10, 10}).has_value()) << "goal outside the world";
  EXPECT_TRUE(planner.plan({0, 0}, {2.0, 1.0}).has_value());
}

TEST(SimPlanner, FollowerDrivesTheBaseToTheGoalWithoutBumping) {
  const World w = test::roomWithPartition();
  const PathPlanner planner = plannerFor(w);
  const auto path = planner.plan({-1.5, -1.0}, {1.5, -1.0});
  ASSERT_TRUE(path.has_value());
  const Collider collider(w);
  DiffDrive drive(collider, {}, {-1.5, -1.0, 0.0});
  PathFollower follower(*path);
  int steps = 0, bumps = 0;
  for (; steps < 100 * 120 && !follower.done(); ++steps) {  // at most 120 s at 100 Hz
    const VelocityCmd cmd = follower.update(drive.state().pose);
    drive.step(cmd.v, cmd.w, 0.01);
    bumps += drive.state().bumped ? 1 : 0;
  }
  EXPECT_TRUE(follower.done());
  EXPECT_EQ(bumps, 0);
  EXPECT_NEAR(drive.state().pose.x, 1.5, 0.1);
  EXPECT_NEAR(drive.state().pose.y, -1.0, 0.1);
  EXPECT_LT(steps * 0.01, 1.5 * length(*path) / 0.2 + 20) << "no dawdling: near the 0.2 m/s limit";
}

TEST(SimPlanner, FigureEightFitsTheRoomAndReturnsToTheStart) {
  const World w = test::room();
  const PathPlanner planner = plannerFor(w);
  const auto eight = figureEight({0, 0, 0}, planner);
  ASSERT_EQ(eight.size(), 16u);
  EXPECT_NEAR(eight.back().x, 0.0, 1e-9);
  EXPECT_NEAR(eight.back().y, 0.0, 1e-9);
  for (const Point2& p : eight) EXPECT_GE(planner.clearance(p), 0.35);
  EXPECT_TRUE(figureEight({2.8, 1.8, 0}, planner).empty()) << "no room in the corner";
}

class WaypointFiles : public ::testing::Test {
 protected:
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("explorb-waypoints-" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

TEST_F(WaypointFiles, RouteYamlAndTextParse) {
  const auto yaml = loadWaypoints(write("route.yaml",
                                        "mode: inorder\nposes:\n  - pose:\n      position: {x: 1.5, y: -2.0, z: 0}\n"
                                        "      orientation: {x: 0, y: 0, z: 0, w: 1}\n"
                                        "  - pose:\n      position: {x: 3.0, y: 0.25, z: 0}\n"));
  ASSERT_TRUE(std::holds_alternative<std::vector<Point2>>(yaml)) << std::get<std::string>(yaml);
  const auto& y = std::get<std::vector<Point2>>(yaml);
  ASSERT_EQ(y.size(), 2u);
  EXPECT_EQ(y[1].x, 3.0);
  EXPECT_EQ(y[1].y, 0.25);
  const auto text = loadWaypoints(write("path.txt", "# x y\n1 2\n\n  -0.5 4.25  # a comment\n"));
  ASSERT_TRUE(std::holds_alternative<std::vector<Point2>>(text)) << std::get<std::string>(text);
  EXPECT_EQ(std::get<std::vector<Point2>>(text).size(), 2u);
  EXPECT_EQ(std::get<std::vector<Point2>>(text)[1].x, -0.5);
}

TEST_F(WaypointFiles, BadFilesNameTheProblem) {
  auto error = [](const std::variant<std::vector<Point2>, std::string>& r) {
    return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : std::string("(parsed)");
  };
  EXPECT_NE(error(loadWaypoints(write("bad.txt", "1 2\n3 four\n"))).find("bad.txt:2: expected \"x y\""),
            std::string::npos);
  EXPECT_NE(error(loadWaypoints(write("extra.txt", "1 2 3\n"))).find("extra.txt:1"), std::string::npos);
  EXPECT_NE(error(loadWaypoints(write("empty.txt", "# nothing\n"))).find("no waypoints"), std::string::npos);
  EXPECT_NE(error(loadWaypoints(write("r.yaml", "poses:\n  - pose: {}\n"))).find("poses[0] has no pose.position"),
            std::string::npos);
  EXPECT_NE(error(loadWaypoints(write("n.yaml", "mode: x\n"))).find("expected a 'poses' list"), std::string::npos);
  EXPECT_NE(error(loadWaypoints((dir / "missing.txt").string())).find("missing.txt: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace explorb::sim
