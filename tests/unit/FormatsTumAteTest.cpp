// The TUM formats and the absolute trajectory error: the shared 7-Scenes folder loads with its
// intrinsics; rgb/depth lists pair by nearest stamp; bad lines are named; trajectories round-trip;
// ATE is zero for a rigidly moved copy (the alignment undoes the motion), equals the injected
// error for a known perturbation, associates closest stamps first, and refuses disjoint clocks.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "drivers/formats/Ate.hpp"
#include "drivers/formats/Tum.hpp"

namespace explorb::formats {
namespace {

namespace fs = std::filesystem;

const std::string kSevenScenes = std::string(EXPLORB_SOURCE_DIR) + "/../shared/data/rgbd/7scenes-50";

class TempDir : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("explorb-tum-" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
};

TEST(Tum, SevenScenesLoadsWithItsIntrinsics) {
  if (!fs::exists(kSevenScenes)) GTEST_SKIP() << "no " << kSevenScenes;
  auto d = tum::loadDataset(kSevenScenes);
  ASSERT_TRUE(std::holds_alternative<tum::Dataset>(d)) << std::get<std::string>(d);
  const tum::Dataset& ds = std::get<tum::Dataset>(d);
  EXPECT_EQ(ds.frames.size(), 50u);
  ASSERT_TRUE(ds.intrinsics);
  EXPECT_EQ(ds.intrinsics->fx, 585.0);
  EXPECT_EQ(ds.intrinsics->cy, 240.0);
  EXPECT_TRUE(fs::exists(ds.frames.front().rgbPath));
  EXPECT_TRUE(fs::exists(ds.frames.back().depthPath));
  EXPECT_NEAR(ds.frames[1].rgbStamp - ds.frames[0].rgbStamp, 1.0 / 30, 1e-5);
}

TEST_F(TempDir, ListsPairByNearestStampAndBadLinesAreNamed) {
  write("rgb.txt", "# rgb\n1.000 rgb/a.png\n1.033 rgb/b.png\n1.500 rgb/lonely.png\n");
  write("depth.txt", "1.010 depth/a.png\n1.030 depth/b.png\n");
  auto d = tum::loadDataset(dir.string());
  ASSERT_TRUE(std::holds_alternative<tum::Dataset>(d)) << std::get<std::string>(d);
  const auto& frames = std::get<tum::Dataset>(d).frames;
  ASSERT_EQ(frames.size(), 2u) << "the 1.5 s image has no depth within 20 ms";
  EXPECT_EQ(fs::path(frames[0].depthPath).filename(), "a.png");
  EXPECT_EQ(fs::path(frames[1].depthPath).filename(), "b.png");
  EXPECT_FALSE(std::get<tum::Dataset>(d).intrinsics);
  write("associations.txt", "1.0 rgb/a.png 1.01\n");
  auto bad = tum::loadDataset(dir.string());
  ASSERT_TRUE(std::holds_alternative<std::string>(bad));
  EXPECT_NE(std::get<std::string>(bad).find(
                "associations.txt:1: expected \"rgb_timestamp rgb_file depth_timestamp depth_file\""),
            std::string::npos)
      << std::get<std::string>(bad);
  auto missing = tum::loadDataset((dir / "nope").string());
  EXPECT_NE(std::get<std::string>(missing).find("not a folder"), std::string::npos);
}

std::vector<tum::StampedPose> circle(int n, double radius) {
  std::vector<tum::StampedPose> out;
  for (int i = 0; i < n; ++i) {
    tum::StampedPose p;
    p.stamp = 10.0 + i / 30.0;
    const double a = 2 * M_PI * i / n;
    p.pose.translation() = Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0.1 * std::sin(3 * a));
    p.pose.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(p);
  }
  return out;
}

TEST_F(TempDir, TrajectoriesRoundTrip) {
  const auto poses = circle(20, 1.0);
  ASSERT_EQ(tum::writeTrajectory((dir / "t.tum").string(), poses), "");
  EXPECT_FALSE(fs::exists(dir / "t.tum.part"));
  auto back = tum::readTrajectory((dir / "t.tum").string());
  ASSERT_TRUE(std::holds_alternative<std::vector<tum::StampedPose>>(back)) << std::get<std::string>(back);
  const auto& b = std::get<0>(back);
  ASSERT_EQ(b.size(), 20u);
  EXPECT_NEAR((b[7].pose.translation() - poses[7].pose.translation()).norm(), 0, 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(b[7].pose.linear().transpose() * poses[7].pose.linear()).angle(), 0, 1e-6);
  write("bad.tum", "1 2 3\n");
  auto bad = tum::readTrajectory((dir / "bad.tum").string());
  EXPECT_NE(std::get<std::string>(bad).find("bad.tum:1: expected \"timestamp tx ty tz qx qy qz qw\""),
            std::string::npos);
}

TEST(Ate, RigidlyMovedCopyHasZeroErrorAndTheAlignmentUndoesTheMotion) {
  const auto gt = circle(100, 2.0);
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  motion.translation() = Eigen::Vector3d(5, -3, 1);
  auto est = gt;
  for (auto& p : est) p.pose = motion * p.pose;
  auto r = formats::absoluteTrajectoryError(gt, est);
  ASSERT_TRUE(std::holds_alternative<formats::AteResult>(r)) << std::get<std::string>(r);
  const auto& a = std::get<formats::AteResult>(r);
  EXPECT_EQ(a.pairs, 100u);
  EXPECT_LT(a.rmse, 1e-9);
  EXPECT_TRUE((a.alignment * motion).matrix().isIdentity(1e-9)) << "reference = alignment * estimate";
}

TEST(Ate, KnownPerturbationGivesItsRmse) {
  const auto gt = circle(400, 2.0);
  auto est = gt;
  // Alternating +-1 cm along z: no rigid motion removes it (its mean is zero), RMSE 1 cm.
  for (std::size_t i = 0; i < est.size(); ++i) est[i].pose.translation().z() += i % 2 == 0 ? 0.01 : -0.01;
  const auto a = std::get<formats::AteResult>(formats::absoluteTrajectoryError(gt, est));
  EXPECT_NEAR(a.rmse, 0.01, 1e-4);
  EXPECT_NEAR(a.max, 0.01, 1e-4);
}

TEST(Ate, AssociationClosestFirstAndDisjointClocksRefused) {
  const auto gt = circle(50, 1.0);
  auto est = gt;
  for (auto& p : est) p.stamp += 0.005;  // within 20 ms: every pose pairs with its own
  EXPECT_LT(std::get<formats::AteResult>(formats::absoluteTrajectoryError(gt, est)).rmse, 1e-9);
  for (auto& p : est) p.stamp += 100;
  auto r = formats::absoluteTrajectoryError(gt, est);
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  EXPECT_NE(std::get<std::string>(r).find("only 0 poses associate"), std::string::npos);
}

}  // namespace
}  // namespace explorb::formats
