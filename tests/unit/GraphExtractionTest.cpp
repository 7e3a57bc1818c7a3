// The weighted pose graph from a map (issue 8): the reduced camera Hessian against a dense Schur
// complement built here from the same Jacobians, edges exactly where the covisibility threshold
// says, and edge weights that grow with the shared points and shrink with their distance. The
// incremental extractor (IncrementalExtraction.hpp) against the full rebuild over a sequence of
// snapshots: first, a few keyframes and points moved, a new keyframe with new points, a culled
// keyframe with erased points, everything moved.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "firmware_app/graph/Extraction.hpp"
#include "firmware_app/graph/IncrementalExtraction.hpp"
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
slam::MapSnapshot makeMap(const std::vector<double>& xs, const std::vector<unsigned>& seenBy, double depth,
                          unsigned seed = 1) {
  slam::MapSnapshot s;
  slam::RgbdCamera cam;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> spread(-0.8, 0.8);
  std::vector<Vec3> X;
  for (std::size_t p = 0; p < seenBy.size(); ++p)
    X.push_back(Vec3{spread(rng) * depth * 0.5, spread(rng) * depth * 0.4, depth * (1 + 0.2 * spread(rng))});
  s.points.resize(X.size());
  std::vector<std::vector<slam::MapSnapshot::Observation>> observations(X.size());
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
      f->keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F,
                                static_cast<int>(p % 3));
      f->depth.push_back(static_cast<float>(Xc.z()));
      observations[p].emplace_back(kf.id, static_cast<int>(f->keypoints.size()) - 1);
      kf.points.push_back(static_cast<int>(p));
    }
    kf.features = f;
    s.keyframes.push_back(kf);
  }
  for (std::size_t p = 0; p < X.size(); ++p) s.points[p].Xw = X[p];
  s.setObservations(observations);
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
  const slam::MapSnapshot s =
      makeMap({0, 0.25}, std::vector<unsigned>(static_cast<std::size_t>(shared), 0b11U), depth, 7);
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
  std::printf("[ edge weights ] 60/120/240 points at 2 m: %.3g %.3g %.3g; 120 points at 1.5/3/4.5 m: %.3g %.3g %.3g\n",
              w60, w120, w240, near, mid, far);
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

TEST(PoseGraphExtraction, ANumericallySingularInformationWeighsNothing) {
  // An edge whose coupling had a negative eigenvalue: clipped to zero, the information comes back
  // with +-1e-16 of its norm there, and gamma must not depend on which.
  Eigen::Matrix<double, 6, 6> V = Eigen::HouseholderQR<Mat6>(Mat6::Random()).householderQ();
  slam::Vec6 lambda;
  lambda << 1e6, 5e5, 2e5, 1e5, 3e4, 0;
  EXPECT_EQ(dOptimality(V * lambda.asDiagonal() * V.transpose()), 0);
  lambda(5) = 1e-6;  // 1e-12 of the largest: still rounding
  EXPECT_EQ(dOptimality(V * lambda.asDiagonal() * V.transpose()), 0);
  lambda(5) = 1;  // 1e-6 of the largest: information
  EXPECT_NEAR(dOptimality(V * lambda.asDiagonal() * V.transpose()), std::pow(1e6 * 5e5 * 2e5 * 1e5 * 3e4, 1.0 / 6),
              1e-6);
}

// --- The incremental extractor against the full rebuild.

using SnapshotPtr = std::shared_ptr<const slam::MapSnapshot>;
constexpr int kWorldKeyframes = 13, kPerKeyframe = 70, kNewPoints = 60;

// 13 keyframes (ids 0, 10, ..., 120) 0.15 m apart; 70 points made at each keyframe, seen by it and
// the next three; then 60 points seen by the last two only (what keyframe 120 triangulates with 110).
slam::MapSnapshot world() {
  std::vector<double> xs;
  for (int k = 0; k < kWorldKeyframes; ++k) xs.push_back(0.15 * k);
  std::vector<unsigned> seenBy;
  const unsigned all = (1U << kWorldKeyframes) - 1;
  for (int k = 0; k < kWorldKeyframes; ++k) seenBy.insert(seenBy.end(), kPerKeyframe, (0xFU << k) & all);
  seenBy.insert(seenBy.end(), kNewPoints, 0b11U << (kWorldKeyframes - 2));
  return makeMap(xs, seenBy, 3.0, 3);
}

// Keyframe `id` gone (culled, or not made yet): out of the keyframes and every point's observations.
std::vector<std::vector<slam::MapSnapshot::Observation>> perPoint(const slam::MapSnapshot& s) {
  std::vector<std::vector<slam::MapSnapshot::Observation>> out;
  for (const slam::MapSnapshot::PointView& p : s.points)
    out.emplace_back(s.observationsOf(p).begin(), s.observationsOf(p).end());
  return out;
}

void dropKeyframe(slam::MapSnapshot& s, int id) {
  std::erase_if(s.keyframes, [id](const slam::MapSnapshot::KeyFrameView& k) { return k.id == id; });
  std::vector<std::vector<slam::MapSnapshot::Observation>> observations = perPoint(s);
  for (auto& o : observations) std::erase_if(o, [id](const auto& x) { return x.first == id; });
  s.setObservations(observations);
}

void erasePoints(slam::MapSnapshot& s, std::size_t first, std::size_t count) {
  std::vector<std::vector<slam::MapSnapshot::Observation>> observations = perPoint(s);
  for (std::size_t p = first; p < first + count; ++p) observations[p].clear();
  s.setObservations(observations);
}

void moveKeyframe(slam::MapSnapshot& s, std::size_t index, double by) {
  slam::Vec6 xi;
  xi << 0.01 * by, -0.02 * by, 0.005 * by, 0.03 * by, 0.01 * by, -0.02 * by;
  s.keyframes[index].Tcw = slam::expSE3(xi) * s.keyframes[index].Tcw;
}

void movePoint(slam::MapSnapshot& s, std::size_t p, double by) { s.points[p].Xw += Vec3(0.02, -0.01, 0.03) * by; }

// The first snapshot: the world before keyframe 120 and its new points.
slam::MapSnapshot before120() {
  slam::MapSnapshot s = world();
  dropKeyframe(s, 10 * (kWorldKeyframes - 1));
  erasePoints(s, static_cast<std::size_t>(kWorldKeyframes * kPerKeyframe), kNewPoints);
  return s;
}

// Incremental == full: the same vertices, edges (ends, shared points) and, to rounding, information
// and weights; and every block of H_c' (all pairs, minShared 0) as reducedCameraHessian has it.
void expectSameAsFull(const IncrementalExtractor& x, const PoseGraph& incremental, const slam::MapSnapshot& s) {
  const PoseGraph full = extractPoseGraph(s, slam::RgbdCamera{}, kInvSigma2);
  ASSERT_EQ(incremental.vertices.size(), full.vertices.size());
  for (std::size_t v = 0; v < full.vertices.size(); ++v) {
    EXPECT_EQ(incremental.vertices[v].id, full.vertices[v].id);
    EXPECT_TRUE(incremental.vertices[v].Twc.isApprox(full.vertices[v].Twc, 1e-12));
  }
  ASSERT_EQ(incremental.edges.size(), full.edges.size());
  ASSERT_GT(full.edges.size(), 10U);
  for (std::size_t k = 0; k < full.edges.size(); ++k) {
    const Edge &a = incremental.edges[k], &b = full.edges[k];
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.sharedObservations, b.sharedObservations);
    EXPECT_LE((a.information - b.information).norm(), 1e-9 * b.information.norm()) << b.from << "-" << b.to;
    EXPECT_NEAR(a.weight, b.weight, 1e-9 * b.weight) << b.from << "-" << b.to;
  }
  const ReducedCameraHessian h = reducedCameraHessian(s, slam::RgbdCamera{}, kInvSigma2);
  for (const auto& [key, block] : h.offDiagonal) {
    int shared = -1;
    const int a = s.keyframes[static_cast<std::size_t>(key.first)].id,
              b = s.keyframes[static_cast<std::size_t>(key.second)].id;
    const Mat6* mine = x.block(a, b, &shared);
    ASSERT_NE(mine, nullptr) << key.first << "-" << key.second;
    EXPECT_EQ(shared, h.shared.at(key));
    EXPECT_LE((*mine - block).norm(), 1e-9 * block.norm()) << key.first << "-" << key.second;
  }
}

IncrementalExtractor extractor(int fullRebuildEvery = 1000) {
  IncrementalOptions o;
  o.fullRebuildEvery = fullRebuildEvery;
  return IncrementalExtractor(slam::RgbdCamera{}, kInvSigma2, o);
}

TEST(IncrementalExtraction, EqualsTheFullRebuildThroughMovesNewAndCulledKeyframes) {
  IncrementalExtractor x = extractor();
  // (a) The first snapshot: a full rebuild.
  slam::MapSnapshot s = before120();
  PoseGraph g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_TRUE(x.lastWasFullRebuild());
  const int allPoints = x.pointsRecomputed();
  EXPECT_EQ(allPoints, (kWorldKeyframes - 1) * kPerKeyframe);
  expectSameAsFull(x, g, s);

  // (b) Local BA: keyframes 90 and 100 and ten points moved.
  moveKeyframe(s, 9, 1);
  moveKeyframe(s, 10, -1);
  for (std::size_t p = 0; p < 10; ++p) movePoint(s, 8 * kPerKeyframe + 7 * p, 1);  // made at 80 and 90
  g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_FALSE(x.lastWasFullRebuild());
  expectSameAsFull(x, g, s);
  // Keyframes 90 and 100 see the points made at 60..100 (350; the moved ones among them).
  EXPECT_LT(x.pointsRecomputed(), allPoints / 2);
  EXPECT_GE(x.pointsRecomputed(), 5 * kPerKeyframe);
  EXPECT_LT(x.edgesRecomputed(), static_cast<int>(g.edges.size()));
  std::printf("[ incremental ] (b) %d of %d points, %d of %zu edges recomputed\n", x.pointsRecomputed(), allPoints,
              x.edgesRecomputed(), g.edges.size());

  // (c) Keyframe 120 with its new points (and new observations of old points).
  slam::MapSnapshot w = world();
  for (std::size_t k = 0; k + 1 < w.keyframes.size(); ++k)
    w.keyframes[k] = s.keyframes[k];  // (b)'s poses, the same features
  for (std::size_t p = 0; p < s.points.size(); ++p) w.points[p].Xw = s.points[p].Xw;
  s = w;
  g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_FALSE(x.lastWasFullRebuild());
  EXPECT_EQ(g.vertices.size(), static_cast<std::size_t>(kWorldKeyframes));
  expectSameAsFull(x, g, s);

  // (d) Keyframe 60 culled (the vertices after it shift down), the points made at 30 erased.
  dropKeyframe(s, 60);
  erasePoints(s, 3 * kPerKeyframe, kPerKeyframe);
  g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_FALSE(x.lastWasFullRebuild());
  EXPECT_EQ(g.vertices[6].id, 70);
  EXPECT_EQ(x.block(50, 60), nullptr);
  expectSameAsFull(x, g, s);

  // (e) A global BA: everything moved, a full rebuild.
  for (std::size_t k = 0; k < s.keyframes.size(); ++k) moveKeyframe(s, k, 0.3);
  for (std::size_t p = 0; p < s.points.size(); ++p) movePoint(s, p, -0.2);
  g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_TRUE(x.lastWasFullRebuild());
  expectSameAsFull(x, g, s);

  // And the same snapshot again: nothing to recompute.
  g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_FALSE(x.lastWasFullRebuild());
  EXPECT_EQ(x.pointsRecomputed(), 0);
  EXPECT_EQ(x.edgesRecomputed(), 0);
  expectSameAsFull(x, g, s);
}

TEST(IncrementalExtraction, RebuildsInFullEveryNthRun) {
  IncrementalExtractor x = extractor(3);
  slam::MapSnapshot s = before120();
  std::vector<bool> full;
  for (int run = 0; run < 7; ++run) {
    moveKeyframe(s, 4, 0.5);
    const PoseGraph g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
    full.push_back(x.lastWasFullRebuild());
    expectSameAsFull(x, g, s);
  }
  EXPECT_EQ(full, (std::vector<bool>{true, false, false, true, false, false, true}));
}

// graph_extraction's sliced rebuild: a third of the points a run. The first table and the one after
// a global BA give no graph until whole; the periodic rebuild runs while the old table serves.
TEST(IncrementalExtraction, ASlicedRebuildServesTheOldTableUntilTheNewOneIsWhole) {
  IncrementalOptions o;
  o.fullRebuildEvery = 4;
  const int allPoints = (kWorldKeyframes - 1) * kPerKeyframe;
  o.rebuildSlicePoints = allPoints / 3 + 1;
  IncrementalExtractor x(slam::RgbdCamera{}, kInvSigma2, o);
  slam::MapSnapshot s = before120();
  std::vector<int> fresh, full;
  auto run = [&] {
    const PoseGraph g = x.extract(std::make_shared<const slam::MapSnapshot>(s));
    fresh.push_back(x.lastWasFresh() ? 1 : 0);
    full.push_back(x.lastWasFullRebuild() ? 1 : 0);
    EXPECT_LE(x.pointsRecomputed(), o.rebuildSlicePoints + 4 * kPerKeyframe) << "a slice and a local BA's points";
    if (x.lastWasFresh()) {
      expectSameAsFull(x, g, s);
    } else {
      EXPECT_TRUE(g.vertices.empty());
    }
  };
  for (int r = 0; r < 10; ++r) {
    moveKeyframe(s, 4, 0.5);  // a local BA every run
    run();
  }
  // Runs 0-2 build the first table (whole in run 2); run 6, the 4th after it, starts the next
  // rebuild, built in runs 6-8 while the old table serves; run 8 swaps it in.
  EXPECT_EQ(fresh, (std::vector<int>{0, 0, 1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(full, (std::vector<int>{0, 0, 1, 0, 0, 0, 0, 0, 1, 0}));
  // A global BA: no graph until the rebuild of the moved map is whole, then the full one's.
  for (std::size_t k = 0; k < s.keyframes.size(); ++k) moveKeyframe(s, k, 0.3);
  for (std::size_t p = 0; p < s.points.size(); ++p) movePoint(s, p, -0.2);
  fresh.clear();
  full.clear();
  for (int r = 0; r < 4; ++r) run();
  EXPECT_EQ(fresh, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(full, (std::vector<int>{0, 0, 1, 0}));
}

TEST(IncrementalExtraction, KeyframesOutOfIdOrderFallBackToTheFullRebuild) {
  IncrementalExtractor x = extractor();
  slam::MapSnapshot s = before120();
  (void)x.extract(std::make_shared<const slam::MapSnapshot>(s));
  slam::MapSnapshot reversed = s;
  std::reverse(reversed.keyframes.begin(), reversed.keyframes.end());
  const PoseGraph g = x.extract(std::make_shared<const slam::MapSnapshot>(reversed));
  EXPECT_TRUE(x.lastWasFullRebuild());
  const PoseGraph full = extractPoseGraph(reversed, slam::RgbdCamera{}, kInvSigma2);
  ASSERT_EQ(g.edges.size(), full.edges.size());
  for (std::size_t k = 0; k < full.edges.size(); ++k) EXPECT_EQ(g.edges[k].weight, full.edges[k].weight);
  // Ordered again: rebuilt, then incremental.
  moveKeyframe(s, 2, 1);
  const PoseGraph h = x.extract(std::make_shared<const slam::MapSnapshot>(s));
  EXPECT_TRUE(x.lastWasFullRebuild());
  expectSameAsFull(x, h, s);
}

}  // namespace
}  // namespace explorb::graph
