// The weighted pose graph from a map (issue 8): the reduced camera Hessian against a dense Schur
// complement built here from the same Jacobians, edges exactly where the covisibility threshold
// says, and edge weights that grow with the shared points and shrink with their distance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "firmware_app/graph/Extraction.hpp"
#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::graph {
namespace {

const std::vector<float> kInvSigma2 = {1.0F, 0.694F, 0.482F, 0.335F, 0.233F, 0.162F, 0.112F, 0.078F};

SE3 cameraAt(double x) {  // looking along world +z, moved along x
  SE3 Twc = SE3::Identity();
  Twc.translation() = Vec3(x, 0, 0);
  return Twc.inverse();
}

// Keyframes at `xs`; point p (at depth `depth`, spread over the view) is seen by every keyframe
// whose bit is set in seenBy[p]; observations exact, with depth, at octave p % 3.
slam::MapSnapshot makeMap(const std::vector<double>& xs, const std::vector<unsigned>& seenBy, double depth, unsigned seed = 1) {
  slam::MapSnapshot s;
  slam::RgbdCamera cam;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> spread(-0.8, 0.8);
  std::vector<Vec3> X;
  for (std::size_t p = 0; p < seenBy.size(); ++p) X.emplace_back(spread(rng) * depth * 0.5, spread(rng) * depth * 0.4, depth * (1 + 0.2 * spread(rng)));
  s.points.resize(X.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    auto f = std::make_shared<slam::Frame>();
    f->width = 640;
    f->height = 480;
    slam::MapSnapshot::KeyFrameView kf;
    kf.id = static_cast<int>(10 * k);  // ids are not indices
    kf.Tcw = cameraAt(xs[k]);
    for (std::size_t p = 0; p < X.size(); ++p) {
      if ((seenBy[p] & (1U << k)) == 0) continue;
      const Vec3 Xc = kf.Tcw * X[p];
      const Vec3 uvr = cam.project(Xc);
      f->keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F, static_cast<int>(p % 3));
      f->depth.push_back(static_cast<float>(Xc.z()));
      s.points[p].observations.emplace_back(kf.id, static_cast<int>(f->keypoints.size()) - 1);
      kf.points.push_back(static_cast<int>(p));
    }
    kf.features = f;
    s.keyframes.push_back(kf);
  }
  for (std::size_t p = 0; p < X.size(); ++p) s.points[p].Xw = X[p];
  return s;
}

TEST(PoseGraphExtraction, ReducedCameraHessianEqualsADenseSchurComplement) {
  const std::vector<double> xs{0, 0.3, 0.7};
  std::vector<unsigned> seenBy;
  for (int p = 0; p < 40; ++p) seenBy.push_back(p % 4 == 0 ? 0b011U : p % 4 == 1 ? 0b110U : 0b111U);
  const slam::MapSnapshot s = makeMap(xs, seenBy, 3.0);
  const slam::RgbdCamera cam;
  const ReducedCameraHessian h = reducedCameraHessian(s, cam, kInvSigma2);
  // The full Gauss-Newton Hessian, cameras first (6 each) then points (3 each), built here.
  const int C = 3, P = 40, n = 6 * C + 3 * P;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < C; ++c) {
    const auto& kf = s.keyframes[static_cast<std::size_t>(c)];
    for (std::size_t i = 0; i < kf.points.size(); ++i) {
      const int p = kf.points[i];
      const slam::Observation o = kf.features->observation(i, cam, kInvSigma2);
      const slam::ReprojectionTerms t = slam::reprojection(cam, kf.Tcw, s.points[static_cast<std::size_t>(p)].Xw, o);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, n);
      J.block<3, 6>(0, 6 * c) = t.dPose;
      J.block<3, 3>(0, 6 * C + 3 * p) = t.dPoint;
      H += o.information * J.transpose() * J;
    }
  }
  const Eigen::MatrixXd Hcc = H.topLeftCorner(6 * C, 6 * C), Hcp = H.topRightCorner(6 * C, 3 * P);
  const Eigen::MatrixXd Hpp = H.bottomRightCorner(3 * P, 3 * P);
  const Eigen::MatrixXd reduced = Hcc - Hcp * Hpp.inverse() * Hcp.transpose();
  const double scale = reduced.norm();
  for (int i = 0; i < C; ++i) {
    EXPECT_LT((h.diagonal[static_cast<std::size_t>(i)] - reduced.block<6, 6>(6 * i, 6 * i)).norm(), 1e-9 * scale);
    for (int j = i + 1; j < C; ++j) {
      ASSERT_TRUE(h.offDiagonal.count({i, j}));
      EXPECT_LT((h.offDiagonal.at({i, j}) - reduced.block<6, 6>(6 * i, 6 * j)).norm(), 1e-9 * scale) << i << "-" << j;
    }
  }
  EXPECT_EQ(h.shared.at({0, 1}), 30);
  EXPECT_EQ(h.shared.at({1, 2}), 30);
  EXPECT_EQ(h.shared.at({0, 2}), 20);
  EXPECT_EQ(h.points, 40);
}

TEST(PoseGraphExtraction, EdgesExactlyWhereTheThresholdSays) {
  // 0-1 share 60 points, 0-2 exactly 50, 1-2 only 49.
  std::vector<unsigned> seenBy;
  for (int p = 0; p < 60; ++p) seenBy.push_back(0b011U);
  for (int p = 0; p < 50; ++p) seenBy.push_back(0b101U);
  for (int p = 0; p < 49; ++p) seenBy.push_back(0b110U);
  const slam::MapSnapshot s = makeMap({0, 0.2, 0.4}, seenBy, 2.5);
  const PoseGraph g = extractPoseGraph(s, slam::RgbdCamera{}, kInvSigma2);
  ASSERT_EQ(g.vertices.size(), 3U);
  EXPECT_EQ(g.vertices[1].id, 10);
  ASSERT_EQ(g.edges.size(), 2U);
  EXPECT_EQ(g.edges[0].from, 0);
  EXPECT_EQ(g.edges[0].to, 1);
  EXPECT_EQ(g.edges[0].sharedObservations, 60);
  EXPECT_EQ(g.edges[1].to, 2);
  EXPECT_EQ(g.edges[1].sharedObservations, 50);
  for (const Edge& e : g.edges) {
    EXPECT_GT(e.weight, 0);
    EXPECT_NEAR(e.weight, dOptimality(e.information), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Mat6> eig(e.information);
    EXPECT_GE(eig.eigenvalues().minCoeff(), 0) << "symmetric positive semi-definite";
    EXPECT_LT((e.information - e.information.transpose()).norm(), 1e-12 * e.information.norm());
  }
  ExtractionOptions strict;
  strict.minShared = 51;
  EXPECT_EQ(extractPoseGraph(s, slam::RgbdCamera{}, kInvSigma2, strict).edges.size(), 1U);
}

double pairWeight(int shared, double depth) {
  const slam::MapSnapshot s = makeMap({0, 0.25}, std::vector<unsigned>(static_cast<std::size_t>(shared), 0b11U), depth, 7);
  const PoseGraph g = extractPoseGraph(s, slam::RgbdCamera{}, kInvSigma2);
  return g.edges.size() == 1 ? g.edges[0].weight : -1;
}

TEST(PoseGraphExtraction, WeightsGrowWithSharedPointsAndShrinkWithDistance) {
  const double w60 = pairWeight(60, 2.0), w120 = pairWeight(120, 2.0), w240 = pairWeight(240, 2.0);
  EXPECT_GT(w60, 0);
  EXPECT_GT(w120, 1.5 * w60);
  EXPECT_GT(w240, 1.5 * w120);
  const double near = pairWeight(120, 1.5), mid = pairWeight(120, 3.0), far = pairWeight(120, 4.5);
  EXPECT_GT(near, mid);
  EXPECT_GT(mid, far);
  std::printf("[ edge weights ] 60/120/240 points at 2 m: %.3g %.3g %.3g; 120 points at 1.5/3/4.5 m: %.3g %.3g %.3g\n", w60, w120,
              w240, near, mid, far);
}

TEST(PoseGraphExtraction, AdjointMatchesConjugation) {
  SE3 T = SE3::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.5, -1, 2);
  slam::Vec6 xi;
  xi << 0.01, -0.02, 0.03, 0.1, 0.2, -0.1;
  const SE3 lhs = slam::expSE3(adjoint(T) * xi), rhs = T * slam::expSE3(xi) * T.inverse();
  EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace explorb::graph
