// The SLAM's residuals and motion-only bundle adjustment: the reprojection Jacobians against
// central differences (pose on the left, point), SE(3) exp against Eigen's angle-axis, and pose
// optimisation converging to the truth from a perturbed start while the chi-square test flags
// injected outlier matches.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "firmware_app/slam/optim/PoseOptimizer.hpp"

namespace explorb::slam {
namespace {

SE3 pose(double ax, double ay, double az, double angle, const Vec3& t) {
  SE3 T = SE3::Identity();
  T.linear() = Eigen::AngleAxisd(angle, Vec3(ax, ay, az).normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

TEST(SlamGeometry, ExpOfARotationTwistIsEigensAngleAxis) {
  Vec6 xi;
  xi << 0.3, -0.2, 0.5, 0.1, 0.2, -0.3;
  const SE3 T = expSE3(xi);
  const Mat3 R = Eigen::AngleAxisd(xi.head<3>().norm(), xi.head<3>().normalized()).toRotationMatrix();
  EXPECT_TRUE(T.linear().isApprox(R, 1e-12));
  Vec6 tiny = xi * 1e-12;
  EXPECT_TRUE(expSE3(tiny).matrix().isApprox(SE3::Identity().matrix(), 1e-9));
}

class Jacobians : public ::testing::TestWithParam<bool> {};

TEST_P(Jacobians, AnalyticMatchesCentralDifferences) {
  const bool stereo = GetParam();
  const RgbdCamera cam;
  const SE3 Tcw = pose(1, 2, 3, 0.4, Vec3(0.1, -0.2, 0.3));
  const Vec3 Xw(0.4, -0.3, 2.5);
  Observation o{cam.project(Tcw * Xw) + Vec3(1.5, -2.0, 0.7), stereo, 1.0};
  const ReprojectionTerms t = reprojection(cam, Tcw, Xw, o);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vec6 d = Vec6::Zero();
    d[k] = h;
    const Vec3 plus = reprojection(cam, expSE3(d) * Tcw, Xw, o).residual;
    const Vec3 minus = reprojection(cam, expSE3(-d) * Tcw, Xw, o).residual;
    const Vec3 numeric = (plus - minus) / (2 * h);
    EXPECT_TRUE(numeric.isApprox(t.dPose.col(k), 1e-5)) << "pose column " << k << "\n"
                                                        << numeric.transpose() << "\n"
                                                        << t.dPose.col(k).transpose();
  }
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    d[k] = h;
    const Vec3 numeric =
        (reprojection(cam, Tcw, Xw + d, o).residual - reprojection(cam, Tcw, Xw - d, o).residual) / (2 * h);
    EXPECT_TRUE(numeric.isApprox(t.dPoint.col(k), 1e-5)) << "point column " << k;
  }
  if (!stereo) {
    EXPECT_EQ(t.residual.z(), 0.0);
  }
}
INSTANTIATE_TEST_SUITE_P(StereoAndMono, Jacobians, ::testing::Values(true, false));

TEST(PoseOptimizer, ConvergesFromAPerturbedStartAndFlagsOutliers) {
  const RgbdCamera cam;
  const SE3 truth = pose(0.2, 1, 0.1, 0.3, Vec3(0.5, -0.1, 0.2));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-2, 2), uz(1, 4), upix(0, 640);
  std::normal_distribution<double> noise(0, 0.5);
  std::vector<PoseMatch> matches;
  std::vector<bool> isOutlier;
  while (matches.size() < 300) {
    const Vec3 Xc{ux(rng), ux(rng) * 0.75, uz(rng)};
    const Vec3 z = cam.project(Xc);
    if (z.x() < 0 || z.x() >= 640 || z.y() < 0 || z.y() >= 480) continue;
    PoseMatch m;
    m.Xw = truth.inverse() * Xc;
    const bool outlier = matches.size() % 10 == 0;  // 10 % wrong matches: anywhere in the image
    m.obs.z = outlier ? Vec3{upix(rng), upix(rng) * 0.75, 0} : Vec3(z + Vec3{noise(rng), noise(rng), noise(rng)});
    if (outlier) m.obs.z.z() = m.obs.z.x() - 20;
    m.obs.stereo = matches.size() % 5 != 1;  // most keypoints have depth
    matches.push_back(m);
    isOutlier.push_back(outlier);
  }
  const SE3 start = expSE3((Vec6() << 0.03, -0.02, 0.04, 0.05, -0.04, 0.03).finished()) * truth;  // ~3 deg, ~7 cm
  const PoseResult r = optimizePose(cam, start, matches);
  const SE3 err = r.Tcw * truth.inverse();
  EXPECT_LT(err.translation().norm(), 0.005);
  EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle(), 0.002);
  int flagged = 0, keptGood = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (isOutlier[i] && !matches[i].inlier) ++flagged;
    if (!isOutlier[i] && matches[i].inlier) ++keptGood;
  }
  EXPECT_EQ(flagged, 30) << "every injected outlier fails the chi-square test";
  EXPECT_GE(keptGood, 0.9 * 270) << "at most the test's 5 % of good matches are lost";
  EXPECT_EQ(r.inliers, keptGood);
}

TEST(PoseOptimizer, WithoutTheRobustRoundsOutliersWouldPullThePose) {
  // The control for the test above: one round, outliers never excluded, no Huber: the pose error
  // is visibly worse, so the rounds and the kernel are what make it work.
  const RgbdCamera cam;
  const SE3 truth = SE3::Identity();
  std::vector<PoseMatch> matches;
  for (int i = 0; i < 100; ++i) {
    const Vec3 Xc(-1 + 0.02 * i, 0.5 * std::sin(i), 2 + (i % 7) * 0.2);
    PoseMatch m;
    m.Xw = Xc;
    m.obs = {cam.project(Xc), true, 1.0};
    if (i % 5 == 0) m.obs.z += Vec3(40, -30, 40);
    matches.push_back(m);
  }
  auto copy = matches;
  const PoseResult robust = optimizePose(cam, truth, matches);
  const PoseResult naive = optimizePose(cam, truth, copy, {1, 10, 1e12, 1e12});
  EXPECT_LT(robust.Tcw.translation().norm(), 1e-6);
  EXPECT_GT(naive.Tcw.translation().norm(), 1e-3);
}

}  // namespace
}  // namespace explorb::slam
