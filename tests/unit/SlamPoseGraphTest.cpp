// SE(3) pose-graph optimisation (issue 7) and the rigid alignment of 3-D-3-D correspondences:
// logSE3 inverts expSE3 (also near 0 and near pi); the edge error's analytic Jacobians against
// numeric ones; a 50-pose ring with drifting odometry closed by one loop edge (the drift removed and
// spread over the ring); fixed vertices stay; an exact chain is a fixed point; 500 vertices and
// ~2,900 edges converge to at most the cost of the truth (time printed). Umeyama recovers a motion
// exactly (weighted too), refuses collinear points; RANSAC finds the motion under 60 % outliers,
// finds nothing among random pairs, and repeats itself for a seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "firmware_app/slam/geometry/RigidAlignment.hpp"
#include "firmware_app/slam/optim/PoseGraphOptimizer.hpp"

namespace explorb::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec6 twist(double wx, double wy, double wz, double vx, double vy, double vz) {
  Vec6 x;
  x << wx, wy, wz, vx, vy, vz;
  return x;
}

Vec6 randomTwist(std::mt19937& rng, double rot, double trans) {
  std::normal_distribution<double> g(0, 1);
  const double r[6] = {rot * g(rng), rot * g(rng), rot * g(rng), trans * g(rng), trans * g(rng), trans * g(rng)};
  return twist(r[0], r[1], r[2], r[3], r[4], r[5]);
}

Vec3 centre(const SE3& Tcw) { return -Tcw.linear().transpose() * Tcw.translation(); }

// Information of a twist error with standard deviations sr (rad) and st (m).
Mat6 informationOf(double sr, double st) {
  Mat6 I = Mat6::Zero();
  I.diagonal() << Vec3::Constant(1 / (sr * sr)), Vec3::Constant(1 / (st * st));
  return I;
}

// Measured T_ij = true T_ij exp(n): then the error at the truth is -n, distributed as the information says.
PoseGraphEdge edge(const std::vector<SE3>& truth, int i, int j, const Vec6& noise, const Mat6& info) {
  PoseGraphEdge e;
  e.i = i;
  e.j = j;
  e.Tij = orthonormalised(truth[static_cast<std::size_t>(i)] * truth[static_cast<std::size_t>(j)].inverse() *
                          expSE3(noise));
  e.information = info;
  return e;
}

double rmsCentreError(const std::vector<SE3>& a, const std::vector<SE3>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (centre(a[k]) - centre(b[k])).squaredNorm();
  return std::sqrt(s / static_cast<double>(a.size()));
}

double edgeChi2(const std::vector<SE3>& Tcw, const std::vector<PoseGraphEdge>& edges) {
  std::vector<SE3> copy = Tcw;
  return optimizePoseGraph(copy, std::vector<char>(Tcw.size(), 1), edges, {0, 1e-6}).initialChi2;
}

TEST(Se3Log, InvertsExpIncludingNearZeroAndNearPi) {
  std::mt19937 rng(7);
  std::vector<Vec6> cases = {Vec6::Zero(), twist(0, 0, 0, 1, -2, 3), twist(1e-9, 0, 0, 0.5, 0, 0),
                             twist(0, 1e-6, 2e-6, 1, 1, 1), twist(0.3, -0.2, 0.1, 0.4, 0.5, -0.6)};
  for (const double theta : {1e-3, 1e-2, 0.5, 2.0, kPi - 1e-3, kPi - 1e-6, kPi - 1e-9}) {
    for (int k = 0; k < 5; ++k) {
      Vec6 x = randomTwist(rng, 1, 1);
      x.head<3>() = theta * x.head<3>().normalized();
      cases.push_back(x);
    }
  }
  for (const Vec6& x : cases) {
    const Vec6 y = logSE3(expSE3(x));
    EXPECT_LT((y - x).norm(), 1e-8 * (1 + x.norm())) << "x " << x.transpose() << "\nlog(exp(x)) " << y.transpose();
    // And exp(log(T)) == T for the motion itself.
    EXPECT_TRUE(expSE3(y).isApprox(expSE3(x), 1e-12));
  }
  // A rotation by more than pi comes back as the same motion with |omega| <= pi.
  const Vec6 x = twist(0, 0, 1.5 * kPi, 0.1, 0.2, 0.3);
  const Vec6 y = logSE3(expSE3(x));
  EXPECT_LE(y.head<3>().norm(), kPi + 1e-12);
  EXPECT_TRUE(expSE3(y).isApprox(expSE3(x), 1e-12));
}

TEST(Se3Log, InverseLeftJacobianAgainstNumeric) {
  std::mt19937 rng(3);
  for (const double rot : {1e-4, 0.05, 0.8, 2.5}) {
    const Vec6 xi = randomTwist(rng, rot, 0.7);
    Mat6 numeric;
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      const Vec6 d = h * Vec6::Unit(k);
      numeric.col(k) = (logSE3(expSE3(d) * expSE3(xi)) - logSE3(expSE3(-d) * expSE3(xi))) / (2 * h);
    }
    EXPECT_LT((leftJacobianInverseSE3(xi) - numeric).norm(), 1e-7) << "at " << xi.transpose();
  }
}

TEST(PoseGraph, EdgeJacobiansMatchNumeric) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 Ti = expSE3(randomTwist(rng, 1.0, 2.0)), Tj = expSE3(randomTwist(rng, 1.0, 2.0));
    // Errors from zero to large (up to about 1 rad): the exact J_l^-1 is checked, not J ~ I.
    const double size = trial < 5 ? 0.0 : 0.02 * trial;
    const SE3 Tij = orthonormalised(Ti * Tj.inverse() * expSE3(randomTwist(rng, size, size)));
    const PoseGraphEdgeTerms t = poseGraphEdgeTerms(Ti, Tj, Tij);
    EXPECT_LT((t.error - logSE3(Tij.inverse() * Ti * Tj.inverse())).norm(), 1e-15);
    Mat6 nI, nJ;
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      const Vec6 d = h * Vec6::Unit(k);
      nI.col(k) =
          (poseGraphEdgeTerms(expSE3(d) * Ti, Tj, Tij).error - poseGraphEdgeTerms(expSE3(-d) * Ti, Tj, Tij).error) /
          (2 * h);
      nJ.col(k) =
          (poseGraphEdgeTerms(Ti, expSE3(d) * Tj, Tij).error - poseGraphEdgeTerms(Ti, expSE3(-d) * Tj, Tij).error) /
          (2 * h);
    }
    EXPECT_LT((t.dI - nI).norm(), 1e-6 * (1 + nI.norm())) << "trial " << trial << "\n" << t.dI << "\n\n" << nI;
    EXPECT_LT((t.dJ - nJ).norm(), 1e-6 * (1 + nJ.norm())) << "trial " << trial << "\n" << t.dJ << "\n\n" << nJ;
  }
}

// Poses on a circle of radius r, cameras looking along it with a little pitch and height wobble.
std::vector<SE3> ringTruth(int n, double r, int laps = 1, double climb = 0) {
  std::vector<SE3> Tcw;
  for (int k = 0; k < n; ++k) {
    const double phi = 2 * kPi * laps * k / n;
    SE3 Twc = SE3::Identity();
    Twc.linear() = (Eigen::AngleAxisd(-phi, Vec3::UnitY()) * Eigen::AngleAxisd(0.1 * std::sin(3 * phi), Vec3::UnitX()))
                       .toRotationMatrix();
    Twc.translation() = Vec3(r * std::cos(phi), 0.1 * std::sin(5 * phi) + climb * k, r * std::sin(phi));
    Tcw.push_back(Twc.inverse());
  }
  return Tcw;
}

// The start of an optimisation: vertex 0 at the truth, the rest chained from the odometry edges
// (edge k joins k and k + 1): T_k+1 = T_k,k+1^-1 T_k.
std::vector<SE3> chained(const std::vector<SE3>& truth, const std::vector<PoseGraphEdge>& odometry) {
  std::vector<SE3> Tcw = {truth[0]};
  for (const PoseGraphEdge& e : odometry) Tcw.push_back(orthonormalised(e.Tij.inverse() * Tcw.back()));
  return Tcw;
}

TEST(PoseGraph, RingWithDriftIsClosedByOneLoopEdge) {
  const int n = 50;
  const std::vector<SE3> truth = ringTruth(n, 5.0);
  std::mt19937 rng(5);
  const double sr = 0.001, st = 0.003;
  const Mat6 info = informationOf(sr, st);
  // Odometry biased by 0.6 deg of yaw per step (the drift) plus noise. (Not by a constant step in
  // the camera frame: around a closed circle that sums to zero, a change of scale no loop edge sees.)
  const Vec6 bias = twist(0, 0.01, 0.002, 0, 0, 0);
  std::vector<PoseGraphEdge> edges;
  for (int k = 0; k + 1 < n; ++k) edges.push_back(edge(truth, k, k + 1, bias + randomTwist(rng, sr, st), info));
  std::vector<SE3> Tcw = chained(truth, edges);
  edges.push_back(edge(truth, n - 1, 0, randomTwist(rng, sr, st), info));  // the loop closure
  std::vector<char> fixed(n, 0);
  fixed[0] = 1;
  const double loopBefore = poseGraphEdgeTerms(Tcw[n - 1], Tcw[0], edges.back().Tij).error.norm();
  const double before = rmsCentreError(Tcw, truth);
  const PoseGraphReport rep = optimizePoseGraph(Tcw, fixed, edges);
  const double after = rmsCentreError(Tcw, truth);
  double worstOdometry = 0;
  for (int k = 0; k + 1 < n; ++k)
    worstOdometry = std::max(worstOdometry, poseGraphEdgeTerms(Tcw[k], Tcw[k + 1], edges[k].Tij).error.norm());
  const double loopAfter = poseGraphEdgeTerms(Tcw[n - 1], Tcw[0], edges.back().Tij).error.norm();
  std::printf(
      "[ ring of %d ] %d iterations, %.2f ms, chi2 %.3g -> %.3g; rms centre error %.3f -> %.4f m; loop edge error %.3f "
      "-> %.2g, "
      "worst odometry edge error 0 -> %.3g\n",
      n, rep.iterations, rep.millis, rep.initialChi2, rep.finalChi2, before, after, loopBefore, loopAfter,
      worstOdometry);
  EXPECT_TRUE(rep.converged);
  EXPECT_GT(before, 1.0);         // the drift is real: metres
  EXPECT_LT(after, before / 10);  // and removed (what remains is the noise's random walk)
  EXPECT_LT(loopAfter, loopBefore / 20);
  // Spread over the ring: no edge takes the loop's error (each odometry edge about 1/49 of it).
  EXPECT_LT(worstOdometry, loopBefore / 10);
  EXPECT_LT(rep.finalChi2, rep.initialChi2 / 100);
  EXPECT_TRUE(Tcw[0].matrix() == truth[0].matrix());
}

TEST(PoseGraph, FixedVerticesDoNotMoveAndVertexZeroIsHeldWhenNoneIs) {
  const int n = 20;
  const std::vector<SE3> truth = ringTruth(n, 3.0);
  std::mt19937 rng(9);
  const Mat6 info = informationOf(0.01, 0.01);
  std::vector<PoseGraphEdge> edges;
  for (int k = 0; k < n; ++k)
    for (int d = 1; d <= 3; ++d) edges.push_back(edge(truth, k, (k + d) % n, randomTwist(rng, 0.01, 0.01), info));
  std::vector<SE3> start = truth;
  for (SE3& T : start) T = leftUpdate(randomTwist(rng, 0.05, 0.1), T);
  std::vector<char> fixed(n, 0);
  fixed[3] = fixed[7] = fixed[15] = 1;
  std::vector<SE3> Tcw = start;
  const PoseGraphReport rep = optimizePoseGraph(Tcw, fixed, edges);
  EXPECT_TRUE(rep.converged);
  EXPECT_LT(rep.finalChi2, rep.initialChi2);
  for (int v = 0; v < n; ++v) {
    if (fixed[v])
      EXPECT_TRUE(Tcw[v].matrix() == start[v].matrix()) << "fixed vertex " << v << " moved";
    else
      EXPECT_FALSE(Tcw[v].isApprox(start[v], 1e-6)) << "free vertex " << v << " did not move";
  }
  // No vertex fixed: vertex 0 is held, the others move.
  Tcw = start;
  const PoseGraphReport gauge = optimizePoseGraph(Tcw, std::vector<char>(n, 0), edges);
  EXPECT_TRUE(gauge.converged);
  EXPECT_TRUE(Tcw[0].matrix() == start[0].matrix());
  EXPECT_FALSE(Tcw[1].isApprox(start[1], 1e-6));
  // An empty `fixed` is the same (all free: vertex 0 held).
  std::vector<SE3> again = start;
  optimizePoseGraph(again, {}, edges);
  for (int v = 0; v < n; ++v) EXPECT_TRUE(again[v].isApprox(Tcw[v], 1e-12)) << v;
}

TEST(PoseGraph, ExactChainIsAFixedPoint) {
  const std::vector<SE3> truth = ringTruth(12, 2.0);
  std::vector<PoseGraphEdge> edges;
  for (int k = 0; k + 1 < 12; ++k) edges.push_back(edge(truth, k, k + 1, Vec6::Zero(), informationOf(0.01, 0.02)));
  for (int k = 0; k + 3 < 12; k += 2) edges.push_back(edge(truth, k, k + 3, Vec6::Zero(), informationOf(0.01, 0.02)));
  std::vector<SE3> Tcw = truth;
  std::vector<char> fixed(12, 0);
  fixed[0] = 1;
  const PoseGraphReport rep = optimizePoseGraph(Tcw, fixed, edges);
  EXPECT_TRUE(rep.converged);
  EXPECT_LT(rep.initialChi2, 1e-18);
  EXPECT_LE(rep.finalChi2, rep.initialChi2);
  for (std::size_t v = 0; v < Tcw.size(); ++v) EXPECT_TRUE(Tcw[v].isApprox(truth[v], 1e-12)) << v;
}

TEST(PoseGraph, FiveHundredVerticesConverge) {
  // Five laps of a slowly climbing circle (100 poses a lap): edges to the next 5 poses (odometry and
  // covisibility) and to the same place one lap later (loop closures): 2,885 edges.
  const int n = 500, lap = 100;
  const std::vector<SE3> truth = ringTruth(n, 4.0, 5, 0.002);
  std::mt19937 rng(13);
  const double sr = 0.003, st = 0.01;
  const Mat6 info = informationOf(sr, st);
  std::vector<PoseGraphEdge> odometry, edges;
  for (int k = 0; k + 1 < n; ++k)
    odometry.push_back(edge(truth, k, k + 1, twist(0, 0.002, 0, 0, 0, 0.01) + randomTwist(rng, sr, st), info));
  edges = odometry;
  for (int k = 0; k < n; ++k)
    for (int d = 2; d <= 5 && k + d < n; ++d) edges.push_back(edge(truth, k, k + d, randomTwist(rng, sr, st), info));
  for (int k = 0; k + lap < n; ++k) edges.push_back(edge(truth, k, k + lap, randomTwist(rng, sr, st), info));
  std::vector<SE3> Tcw = chained(truth, odometry);
  std::vector<char> fixed(n, 0);
  fixed[0] = 1;
  const double before = rmsCentreError(Tcw, truth);
  const PoseGraphReport rep = optimizePoseGraph(Tcw, fixed, edges);
  const double after = rmsCentreError(Tcw, truth), atTruth = edgeChi2(truth, edges);
  std::printf(
      "[ %d vertices / %zu edges ] %d iterations, %.1f ms, chi2 %.4g -> %.4g (at the truth %.4g, %zu dof); "
      "rms centre error %.3f -> %.4f m\n",
      n, edges.size(), rep.iterations, rep.millis, rep.initialChi2, rep.finalChi2, atTruth, 6 * (edges.size() - n + 1),
      before, after);
  EXPECT_GT(edges.size(), 2800u);
  EXPECT_TRUE(rep.converged);
  EXPECT_LE(rep.finalChi2, atTruth);  // the optimum explains the measurements at least as well as the truth
  EXPECT_LT(after, before / 10);
}

// --- rigid alignment ---------------------------------------------------------------------------

std::vector<Vec3> randomPoints(std::mt19937& rng, int n, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.push_back(Vec3{u(rng), u(rng), u(rng) + 2 * extent});
  return p;
}

std::vector<Vec3> moved(const SE3& T, const std::vector<Vec3>& a) {
  std::vector<Vec3> b;
  for (const Vec3& p : a) b.push_back(T * p);
  return b;
}

TEST(RigidAlignment, RecoversARandomMotionExactly) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const SE3 T = expSE3(randomTwist(rng, 1.0, 3.0));
    const std::vector<Vec3> a = randomPoints(rng, 3 + 5 * trial, 2.0);
    const auto fit = alignRigid(a, moved(T, a));
    ASSERT_TRUE(fit.has_value());
    EXPECT_TRUE(fit->isApprox(T, 1e-10)) << trial;
    EXPECT_NEAR(fit->linear().determinant(), 1.0, 1e-12);
  }
  // Weights: corrupt half the points, give them weight 0: the rest still give T exactly.
  const SE3 T = expSE3(twist(0.3, -1.0, 2.0, 1, 2, 3));
  const std::vector<Vec3> a = randomPoints(rng, 40, 1.0);
  std::vector<Vec3> b = moved(T, a);
  std::vector<double> w(a.size(), 2.5);
  for (std::size_t i = 0; i < a.size(); i += 2) {
    b[i] += Vec3(0.5, -0.3, 0.2);
    w[i] = 0;
  }
  const auto weighted = alignRigid(a, b, &w);
  ASSERT_TRUE(weighted.has_value());
  EXPECT_TRUE(weighted->isApprox(T, 1e-10));
  EXPECT_FALSE(alignRigid(a, b)->isApprox(T, 1e-3));
  // A planar set is not degenerate (the det fix keeps it a rotation).
  std::vector<Vec3> plane = a;
  for (Vec3& p : plane) p.z() = 1.0;
  const auto planar = alignRigid(plane, moved(T, plane));
  ASSERT_TRUE(planar.has_value());
  EXPECT_TRUE(planar->isApprox(T, 1e-10));
}

TEST(RigidAlignment, CollinearOrTooFewPointsAreDegenerate) {
  std::vector<Vec3> line;
  for (int i = 0; i < 10; ++i) line.push_back(Vec3(1, 2, 3) + 0.37 * i * Vec3(1, -2, 0.5));
  const SE3 T = expSE3(twist(0.2, 0.1, -0.4, 1, 0, 0));
  EXPECT_FALSE(alignRigid(line, moved(T, line)).has_value());
  const RigidFit anyMinimiser = fitRigid(line, moved(T, line));  // what the trajectory error uses
  EXPECT_FALSE(anyMinimiser.unique);
  for (const Vec3& p : line) EXPECT_LT((anyMinimiser.T * p - T * p).norm(), 1e-9);
  std::mt19937 rng(2);
  const std::vector<Vec3> a = randomPoints(rng, 10, 1.0);
  EXPECT_FALSE(alignRigid(a, line).has_value()) << "collinear b";
  EXPECT_FALSE(alignRigid({a[0], a[1]}, {a[0], a[1]}).has_value()) << "two points";
  EXPECT_FALSE(alignRigid({}, {}).has_value());
  EXPECT_FALSE(alignRigid(std::vector<Vec3>(5, a[0]), std::vector<Vec3>(5, a[1])).has_value()) << "coincident";
  EXPECT_FALSE(alignRigid(a, std::vector<Vec3>(a.begin(), a.begin() + 5)).has_value()) << "sizes differ";
}

struct Correspondences {
  SE3 T;
  std::vector<Vec3> a, b;
  std::vector<double> tolerance;
  std::vector<char> outlier;
};

// `n` points 1-5 m in front of a camera, noise growing with depth (Kinect-like sigma = 1.5 mm x z^2),
// a fraction replaced by random points; tolerances 7.815 sigma^2 (chi-square, 3 dof, 95 %).
Correspondences makeCorrespondences(std::mt19937& rng, int n, double outlierFraction) {
  Correspondences c;
  c.T = expSE3(randomTwist(rng, 0.5, 1.0));
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < n; ++i) {
    const double z = 1 + 4 * u(rng);
    const Vec3 p{z * (u(rng) - 0.5), z * (u(rng) - 0.5) * 0.75, z};
    const double sigma = 0.0015 * z * z;
    const bool bad = u(rng) < outlierFraction;
    c.a.push_back(p);
    c.b.push_back(bad ? Vec3{5 * (u(rng) - 0.5), 4 * (u(rng) - 0.5), 1 + 4 * u(rng)}
                      : Vec3(c.T * p + sigma * Vec3{g(rng), g(rng), g(rng)}));
    c.tolerance.push_back(7.815 * sigma * sigma);
    c.outlier.push_back(bad);
  }
  return c;
}

TEST(RigidRansac, FindsTheMotionUnderSixtyPercentOutliers) {
  std::mt19937 rng(31);
  const Correspondences c = makeCorrespondences(rng, 200, 0.6);
  const int truthInliers = static_cast<int>(std::count(c.outlier.begin(), c.outlier.end(), 0));
  const RigidRansacResult r = ransacRigid(c.a, c.b, c.tolerance);
  const double rotErr = Eigen::AngleAxisd(r.T.linear() * c.T.linear().transpose()).angle();
  const double transErr = (r.T.translation() - c.T.translation()).norm();
  std::printf("[ RANSAC 200 pairs, %d inliers ] found %d inliers in %d samples; error %.2f mrad, %.1f mm\n",
              truthInliers, r.inliers, r.iterations, 1000 * rotErr, 1000 * transErr);
  ASSERT_TRUE(r.found);
  EXPECT_LT(r.iterations, 300) << "the adaptive count stops early";
  EXPECT_LT(rotErr, 0.01);
  EXPECT_LT(transErr, 0.02);
  int missed = 0, wrong = 0;
  for (std::size_t i = 0; i < c.a.size(); ++i) {
    missed += !c.outlier[i] && !r.inlier[i];
    wrong += c.outlier[i] && r.inlier[i];
  }
  EXPECT_LE(missed, truthInliers / 10);  // 95 % tolerances: a few true inliers fall outside
  EXPECT_LE(wrong, 2);
  EXPECT_EQ(r.inliers, static_cast<int>(std::count(r.inlier.begin(), r.inlier.end(), 1)));
  // Deterministic for a seed.
  const RigidRansacResult again = ransacRigid(c.a, c.b, c.tolerance);
  EXPECT_EQ(again.iterations, r.iterations);
  EXPECT_EQ(again.inlier, r.inlier);
  EXPECT_TRUE(again.T.matrix() == r.T.matrix());
}

TEST(RigidRansac, NothingAmongRandomPairsNorOnALine) {
  std::mt19937 rng(41);
  const Correspondences c = makeCorrespondences(rng, 200, 1.0);
  const RigidRansacResult r = ransacRigid(c.a, c.b, c.tolerance);
  EXPECT_FALSE(r.found) << r.inliers << " inliers";
  EXPECT_LT(r.inliers, 20);
  EXPECT_EQ(r.iterations, 300);
  EXPECT_EQ(r.inlier.size(), c.a.size());
  // Points on a line: every sample is degenerate.
  std::vector<Vec3> line;
  for (int i = 0; i < 50; ++i) line.push_back(Vec3(0, 0, 1) + 0.05 * i * Vec3(1, 1, 1));
  const RigidRansacResult l = ransacRigid(line, moved(c.T, line), std::vector<double>(line.size(), 1e-4));
  EXPECT_FALSE(l.found);
  EXPECT_EQ(l.inliers, 0);
  EXPECT_FALSE(ransacRigid({line[0], line[1]}, {line[0], line[1]}, {1, 1}).found);
}

}  // namespace
}  // namespace explorb::slam
