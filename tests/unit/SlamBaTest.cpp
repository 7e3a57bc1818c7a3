// Local bundle adjustment (issue 6): convergence on a synthetic RGB-D scene to the truth and to the
// noise level, outlier flagging and its effect, the Schur complement and the CHOLMOD-solved LM
// step against dense normal equations built here independently from the reprojection Jacobians,
// interruption, fixed variables, and CHOLMOD's log-determinant. (Speed belongs to a benchmark:
// explorb-bench-slam, still to come; a 10-keyframe, 2000-point BA took 24-42 ms when written.)
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "firmware_app/slam/optim/BundleAdjuster.hpp"

namespace explorb::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

SE3 lookAt(const Vec3& C, const Vec3& target) {
  const Vec3 z = (target - C).normalized();
  const Vec3 x = Vec3(0, 1, 0).cross(z).normalized();  // camera y points down (world +y)
  const Vec3 y = z.cross(x);
  Mat3 Rwc;
  Rwc << x, y, z;
  SE3 T = SE3::Identity();
  T.linear() = Rwc.transpose();
  T.translation() = -Rwc.transpose() * C;
  return T;
}

Vec3 centre(const SE3& Tcw) { return -Tcw.linear().transpose() * Tcw.translation(); }
double angleDeg(const SE3& a, const SE3& b) {
  return Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() * 180 / kPi;
}

struct SceneSpec {
  int cameras{8};
  int points{300};
  double radius{2.5};
  double arcDeg{60};
  double viewProbability{0.8};
  double stereoFraction{0.7};
  double noisePx{0.5};  // at octave 0; sigma = noisePx * 1.2^octave, information = 1 / sigma^2
  double outlierFraction{0};
  unsigned seed{1};
};

struct Scene {
  RgbdCamera cam;
  std::vector<BaCamera> truthCams, cams;
  std::vector<BaPoint> truthPts, pts;
  std::vector<BaObservation> obs;
  std::vector<char> injected;  // per observation: a gross outlier
};

// Cameras on an arc looking at points in a box; camera 0 fixed; noisy observations; the estimates
// start from the truth perturbed by `rotDeg` / `transM` (cameras) and `pointM` (points).
Scene makeScene(const SceneSpec& s, double rotDeg = 1, double transM = 0.02, double pointM = 0.03) {
  Scene sc;
  std::mt19937 rng(s.seed), outliers(s.seed + 1000);
  std::uniform_real_distribution<double> uni(0, 1), bad(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  // Each vector's coordinates drawn last first: the scene the tolerances below were measured on
  // (GCC's order of the unsequenced draws these once were), whatever the compiler.
  auto draw = [&](auto& d) {
    const double z = d(rng), y = d(rng), x = d(rng);
    return Vec3{x, y, z};
  };
  auto direction = [&] { return draw(gauss).normalized(); };
  for (int i = 0; i < s.cameras; ++i) {
    const double a = (-s.arcDeg / 2 + s.arcDeg * i / std::max(1, s.cameras - 1)) * kPi / 180;
    const Vec3 C(s.radius * std::sin(a), -0.3 + 0.1 * std::cos(3.0 * i), -s.radius * std::cos(a));
    sc.truthCams.push_back({lookAt(C, Vec3::Zero()), i == 0});
  }
  for (int j = 0; j < s.points; ++j)
    sc.truthPts.push_back({(2 * draw(uni) - Vec3::Ones()).cwiseProduct(Vec3{1.0, 0.7, 0.5}), false});
  for (int i = 0; i < s.cameras; ++i) {
    for (int j = 0; j < s.points; ++j) {
      const Vec3 Xc = sc.truthCams[i].Tcw * sc.truthPts[j].Xw;
      if (Xc.z() < 0.3) continue;
      const Vec3 z = sc.cam.project(Xc);
      if (z.x() < 0 || z.x() >= 640 || z.y() < 0 || z.y() >= 480 || uni(rng) > s.viewProbability) continue;
      const int octave = static_cast<int>(uni(rng) * 3);
      const double sigma = s.noisePx * std::pow(1.2, octave);
      BaObservation o;
      o.camera = i;
      o.point = j;
      o.obs.stereo = uni(rng) < s.stereoFraction;
      o.obs.information = 1 / (sigma * sigma);
      o.obs.z = z + sigma * draw(gauss);
      const bool outlier = bad(outliers) < s.outlierFraction;  // its own generator: same scene with or without
      if (outlier) {
        const double du = (bad(outliers) < 0.5 ? -1 : 1) * (15 + 25 * bad(outliers));
        const double dv = (bad(outliers) < 0.5 ? -1 : 1) * (15 + 25 * bad(outliers));
        o.obs.z += Vec3(du, dv, du);
      }
      sc.obs.push_back(o);
      sc.injected.push_back(outlier);
    }
  }
  sc.cams = sc.truthCams;
  sc.pts = sc.truthPts;
  for (BaCamera& c : sc.cams) {
    if (c.fixed) continue;
    SE3 D = SE3::Identity();
    D.linear() = Eigen::AngleAxisd(rotDeg * kPi / 180, direction()).toRotationMatrix();
    D.translation() = transM * direction();
    c.Tcw = D * c.Tcw;
  }
  for (BaPoint& p : sc.pts) p.Xw += pointM * direction();
  return sc;
}

struct Errors {
  double camMaxMm{0}, rotMaxDeg{0}, pointRmsMm{0};
};

// Estimate a against b: the worst camera centre and rotation, the rms point (over `kept` if given).
Errors difference(const std::vector<BaCamera>& ca, const std::vector<BaPoint>& pa, const std::vector<BaCamera>& cb,
                  const std::vector<BaPoint>& pb, const std::vector<char>* kept = nullptr) {
  Errors e;
  for (size_t i = 0; i < ca.size(); ++i) {
    e.camMaxMm = std::max(e.camMaxMm, 1000 * (centre(ca[i].Tcw) - centre(cb[i].Tcw)).norm());
    e.rotMaxDeg = std::max(e.rotMaxDeg, angleDeg(ca[i].Tcw, cb[i].Tcw));
  }
  double s = 0;
  int n = 0;
  for (size_t j = 0; j < pa.size(); ++j) {
    if (kept != nullptr && !(*kept)[j]) continue;
    s += (pa[j].Xw - pb[j].Xw).squaredNorm();
    ++n;
  }
  e.pointRmsMm = 1000 * std::sqrt(s / std::max(1, n));
  return e;
}

Errors errors(const Scene& sc, const std::vector<char>* kept = nullptr) {
  return difference(sc.cams, sc.pts, sc.truthCams, sc.truthPts, kept);
}

// The points with at least two inlier observations: those a map keeps after the BA.
std::vector<char> keptPoints(const Scene& sc) {
  std::vector<int> n(sc.pts.size(), 0);
  for (const BaObservation& o : sc.obs) n[o.point] += o.inlier ? 1 : 0;
  std::vector<char> kept(sc.pts.size());
  for (size_t j = 0; j < kept.size(); ++j) kept[j] = n[j] >= 2;
  return kept;
}

// chi2 and residual rows over all observations (flags ignored), or those of the `kept` points.
std::pair<double, int> chi2All(const Scene& sc, const std::vector<char>* kept = nullptr) {
  double chi2 = 0;
  int dims = 0;
  for (size_t k = 0; k < sc.obs.size(); ++k) {
    if (kept != nullptr && !(*kept)[sc.obs[k].point]) continue;
    const BaObservation& o = sc.obs[k];
    chi2 += reprojection(sc.cam, sc.cams[o.camera].Tcw, sc.pts[o.point].Xw, o.obs).residual.squaredNorm() *
            o.obs.information;
    dims += o.obs.stereo ? 3 : 2;
  }
  return {chi2, dims};
}

// The normal equations built densely from the full Jacobian (free cameras first, then free
// points, in index order), information x Huber weight (robust) per observation.
void denseNormalEquations(const Scene& sc, bool robust, Eigen::MatrixXd& H, Eigen::VectorXd& b) {
  std::vector<int> cv(sc.cams.size(), -1), pv(sc.pts.size(), -1);
  int n = 0;
  for (size_t i = 0; i < sc.cams.size(); ++i)
    if (!sc.cams[i].fixed) cv[i] = n, n += 6;
  for (size_t j = 0; j < sc.pts.size(); ++j)
    if (!sc.pts[j].fixed) pv[j] = n, n += 3;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(sc.obs.size()), n);
  Eigen::VectorXd r(J.rows()), w(J.rows());
  for (size_t k = 0; k < sc.obs.size(); ++k) {
    const BaObservation& o = sc.obs[k];
    const ReprojectionTerms t = reprojection(sc.cam, sc.cams[o.camera].Tcw, sc.pts[o.point].Xw, o.obs);
    const auto row = 3 * static_cast<Eigen::Index>(k);
    if (cv[o.camera] >= 0) J.block<3, 6>(row, cv[o.camera]) = t.dPose;
    if (pv[o.point] >= 0) J.block<3, 3>(row, pv[o.point]) = t.dPoint;
    r.segment<3>(row) = t.residual;
    const double e2 = t.residual.squaredNorm() * o.obs.information, d2 = o.obs.stereo ? 7.815 : 5.991;
    w.segment<3>(row).setConstant(o.obs.information * (robust && e2 > d2 ? std::sqrt(d2 / e2) : 1.0));
  }
  H = J.transpose() * w.asDiagonal() * J;
  b = J.transpose() * w.asDiagonal() * r;
}

TEST(SlamBa, ConvergesToTheTruthAndTheNoiseLevel) {
  Scene sc = makeScene({});
  Scene fromTruth = makeScene({}, 0, 0, 0);  // the same observations, started at the truth
  const Errors before = errors(sc);
  BundleAdjuster ba;
  const BaReport rep = ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam);
  ba.optimize(fromTruth.cams, fromTruth.pts, fromTruth.obs, fromTruth.cam);
  // A point whose observations are few and include a false alarm may be left with fewer than two
  // inliers (ORB-SLAM2 culls it): such points are not compared.
  const std::vector<char> kept = keptPoints(sc);
  const int dropped = static_cast<int>(std::count(kept.begin(), kept.end(), 0));
  const Errors after = errors(sc, &kept);
  const Errors gap = difference(sc.cams, sc.pts, fromTruth.cams, fromTruth.pts);
  const auto [chi2, dims] = chi2All(sc, &kept);  // every observation of the kept points, flags ignored
  const double perDof =
      chi2 / (dims - 6 * (static_cast<int>(sc.cams.size()) - 1) - 3 * (static_cast<int>(sc.pts.size()) - dropped));
  std::printf(
      "[ BA 8 cams / 300 pts / %zu obs ] %d iterations, %.2f ms; against the truth: camera centre max %.2f -> %.2f mm, "
      "rotation max %.3f -> %.4f deg, points rms %.1f -> %.2f mm (%d dropped); against the optimum reached from the "
      "truth: %.2e mm, "
      "%.2e deg, %.2e mm; chi2 %.0f -> %.0f, chi2/dof (all obs of kept points) %.3f; flagged %d (%.1f %%)\n",
      sc.obs.size(), rep.iterations, rep.millis, before.camMaxMm, after.camMaxMm, before.rotMaxDeg, after.rotMaxDeg,
      before.pointRmsMm, after.pointRmsMm, dropped, gap.camMaxMm, gap.rotMaxDeg, gap.pointRmsMm, rep.initialChi2,
      rep.finalChi2, perDof, rep.outliers, 100.0 * rep.outliers / static_cast<double>(sc.obs.size()));
  EXPECT_LE(dropped, 3);
  EXPECT_FALSE(rep.interrupted);
  // The truth within the scene's own uncertainty (0.5-0.7 px noise, cameras 2.5 m from the points)...
  EXPECT_LT(after.camMaxMm, 8.0);
  EXPECT_LT(after.rotMaxDeg, 0.2);
  EXPECT_LT(after.pointRmsMm, 8.0);
  // ... because it reached the optimum itself,
  EXPECT_LT(gap.camMaxMm, 0.05);
  EXPECT_LT(gap.rotMaxDeg, 1e-3);
  EXPECT_LT(gap.pointRmsMm, 0.05);
  // where the residuals are the noise.
  EXPECT_GT(perDof, 0.85);
  EXPECT_LT(perDof, 1.15);
  EXPECT_LT(rep.finalChi2, rep.initialChi2 / 20);
  // Gaussian noise only: the 95 % test flags at most about 5 % of the observations.
  EXPECT_LT(rep.outliers, static_cast<int>(0.07 * static_cast<double>(sc.obs.size())));
  EXPECT_EQ(rep.inliers + rep.outliers, static_cast<int>(sc.obs.size()));
}

TEST(SlamBa, OutliersAreFlaggedAfterTheFirstPhaseAndDoNotBias) {
  SceneSpec spec;
  spec.outlierFraction = 0.05;
  spec.seed = 7;
  const Scene start = makeScene(spec);
  Scene clean = start;  // the same scene without the injected observations
  clean.obs.clear();
  clean.injected.clear();
  int injected = 0;
  for (size_t k = 0; k < start.obs.size(); ++k) {
    injected += start.injected[k];
    if (!start.injected[k]) clean.obs.push_back(start.obs[k]), clean.injected.push_back(0);
  }
  ASSERT_GT(injected, 50);

  // The first phase alone: the flags it leaves.
  Scene first = start;
  BaOptions onlyFirst;
  onlyFirst.refineIterations = 0;
  BundleAdjuster ba;
  ba.optimize(first.cams, first.pts, first.obs, first.cam, onlyFirst);
  int caught = 0, falseAlarms = 0;
  for (size_t k = 0; k < first.obs.size(); ++k) {
    if (first.injected[k])
      caught += first.obs[k].inlier ? 0 : 1;
    else
      falseAlarms += first.obs[k].inlier ? 0 : 1;
  }
  const int good = static_cast<int>(first.obs.size()) - injected;

  Scene full = start;
  const BaReport rep = ba.optimize(full.cams, full.pts, full.obs, full.cam);
  ba.optimize(clean.cams, clean.pts, clean.obs, clean.cam);
  Scene plain = start;  // least squares over everything: no kernel, no exclusion
  BaOptions ls;
  ls.robust = false;
  ls.refineIterations = 0;
  ls.iterations = 15;
  ba.optimize(plain.cams, plain.pts, plain.obs, plain.cam, ls);

  // Points left with fewer than two inliers (one outlier among few observations: the map culls
  // them) are compared nowhere; each must have had an injected outlier.
  const std::vector<char> kept = keptPoints(full);
  int dropped = 0, droppedInnocent = 0;
  for (size_t j = 0; j < kept.size(); ++j) {
    if (kept[j]) continue;
    ++dropped;
    bool hit = false;
    for (size_t k = 0; k < start.obs.size(); ++k)
      hit = hit || (start.obs[k].point == static_cast<int>(j) && start.injected[k]);
    droppedInnocent += hit ? 0 : 1;
  }
  const Errors robust = errors(full, &kept), reference = errors(clean, &kept), biased = errors(plain, &kept);
  const Errors bias = difference(full.cams, full.pts, clean.cams, clean.pts, &kept);
  const Errors lsBias = difference(plain.cams, plain.pts, clean.cams, clean.pts, &kept);
  const int dof =
      rep.dimensions - 6 * (static_cast<int>(full.cams.size()) - 1) - 3 * (static_cast<int>(kept.size()) - dropped);
  std::printf(
      "[ BA outliers ] %d injected of %zu, %d flagged after phase 1 (%d false alarms of %d, %.1f %%); final flagged "
      "%d, "
      "%d points dropped; chi2/dof (final inliers) %.3f\n"
      "                against the truth: robust camera %.2f mm / %.4f deg, points %.2f mm; without the outliers %.2f "
      "mm / %.4f deg, "
      "%.2f mm; least squares %.2f mm / %.4f deg, %.2f mm\n"
      "                against the run without the outliers: robust %.2f mm / %.4f deg, points %.2f mm; least squares "
      "%.2f mm / %.4f deg, %.2f mm\n",
      injected, start.obs.size(), caught, falseAlarms, good, 100.0 * falseAlarms / good, rep.outliers, dropped,
      rep.finalChi2 / dof, robust.camMaxMm, robust.rotMaxDeg, robust.pointRmsMm, reference.camMaxMm,
      reference.rotMaxDeg, reference.pointRmsMm, biased.camMaxMm, biased.rotMaxDeg, biased.pointRmsMm, bias.camMaxMm,
      bias.rotMaxDeg, bias.pointRmsMm, lsBias.camMaxMm, lsBias.rotMaxDeg, lsBias.pointRmsMm);
  EXPECT_EQ(caught, injected);
  EXPECT_LT(falseAlarms, static_cast<int>(0.07 * good));
  for (size_t k = 0; k < full.obs.size(); ++k) {
    if (full.injected[k]) {
      EXPECT_FALSE(full.obs[k].inlier) << "observation " << k;
    }
  }
  EXPECT_EQ(droppedInnocent, 0);
  EXPECT_LE(dropped, 6);
  EXPECT_LT(bias.camMaxMm, 2.0);
  EXPECT_LT(bias.pointRmsMm, 4.0);
  EXPECT_GT(lsBias.camMaxMm, 5 * bias.camMaxMm);
  EXPECT_GT(lsBias.pointRmsMm, 5 * bias.pointRmsMm);
  EXPECT_GT(biased.pointRmsMm, 2 * robust.pointRmsMm);
}

Scene smallScene(unsigned seed) {
  SceneSpec s;
  s.cameras = 3;
  s.points = 10;
  s.viewProbability = 1;
  s.seed = seed;
  Scene sc = makeScene(s);
  sc.pts[4].fixed = true;  // a fixed point: its observations only reach the camera blocks
  return sc;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

TEST(SlamBa, SchurComplementMatchesTheDenseInverse) {
  for (bool robust : {false, true}) {
    const Scene sc = smallScene(3);
    BundleAdjuster ba;
    const BaHessian h = ba.hessian(sc.cams, sc.pts, sc.obs, sc.cam, true, robust);
    Eigen::MatrixXd H;
    Eigen::VectorXd b;
    denseNormalEquations(sc, robust, H, b);
    const int nc = 6 * static_cast<int>(h.cameras.size()), np = 3 * static_cast<int>(h.points.size());
    ASSERT_EQ(nc, 12);
    ASSERT_EQ(np, 27);
    ASSERT_EQ(H.rows(), nc + np);
    EXPECT_LT(relative(h.H, H), 1e-12);
    EXPECT_LT((h.b - b).norm() / b.norm(), 1e-12);
    const Eigen::MatrixXd Hcc = H.topLeftCorner(nc, nc), Hcp = H.topRightCorner(nc, np),
                          Hpp = H.bottomRightCorner(np, np);
    const Eigen::MatrixXd Hpp_inv = Hpp.inverse();
    const Eigen::MatrixXd reduced = Hcc - Hcp * Hpp_inv * Hcp.transpose();
    const Eigen::VectorXd gradient = b.head(nc) - Hcp * Hpp_inv * b.tail(np);
    const Eigen::MatrixXd mine(h.reduced);
    std::printf("[ Schur robust=%d ] |S - S_dense| / |S_dense| = %.2e, gradient %.2e\n", robust,
                relative(mine, reduced), (h.reducedGradient - gradient).norm() / gradient.norm());
    EXPECT_LT(relative(mine, reduced), 1e-9);
    EXPECT_LT((h.reducedGradient - gradient).norm() / gradient.norm(), 1e-9);
  }
}

TEST(SlamBa, CholmodLmStepMatchesADenseSolveOfTheFullSystem) {
  for (double lambda : {0.0, 1e-3, 1.0}) {
    for (bool robust : {false, true}) {
      const Scene sc = smallScene(5);
      BundleAdjuster ba;
      const Eigen::VectorXd x = ba.step(sc.cams, sc.pts, sc.obs, sc.cam, lambda, robust);
      Eigen::MatrixXd H;
      Eigen::VectorXd b;
      denseNormalEquations(sc, robust, H, b);
      for (Eigen::Index i = 0; i < H.rows(); ++i)
        H(i, i) += lambda * std::max(H(i, i), 1e-6);  // the documented damping
      const Eigen::VectorXd dense = H.ldlt().solve(-b);
      ASSERT_EQ(x.size(), dense.size());
      const double err = (x - dense).norm() / dense.norm();
      std::printf("[ LM step lambda=%g robust=%d ] |x_cholmod - x_dense| / |x_dense| = %.2e (|x| = %.3g)\n", lambda,
                  robust, err, dense.norm());
      EXPECT_LT(err, 1e-8);
    }
  }
}

TEST(SlamBa, InterruptedBeforeTheCallReturnsAtOnceAndNeverWorse) {
  Scene sc = makeScene({});
  const std::vector<BaCamera> before = sc.cams;
  const double chi2Before = chi2All(sc).first;
  std::atomic<bool> stop{true};
  BundleAdjuster ba;
  const BaReport rep = ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam, {}, &stop);
  EXPECT_TRUE(rep.interrupted);
  EXPECT_LE(rep.iterations, 1);
  bool unchanged = true;
  for (size_t i = 0; i < before.size(); ++i) unchanged = unchanged && sc.cams[i].Tcw.matrix() == before[i].Tcw.matrix();
  EXPECT_TRUE(unchanged || chi2All(sc).first <= chi2Before);

  stop = false;  // a clear flag does not interrupt
  const BaReport rep2 = ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam, {}, &stop);
  EXPECT_FALSE(rep2.interrupted);
  EXPECT_GT(rep2.iterations, 5);
}

TEST(SlamBa, ATimeLimitStopsAfterTheIterationThatFits) {
  Scene sc = makeScene({});
  const double chi2Before = chi2All(sc).first;
  BaOptions o;
  o.maxMillis = 1e-6;  // nothing fits after the first iteration
  BundleAdjuster ba;
  const BaReport rep = ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam, o);
  EXPECT_TRUE(rep.interrupted);
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_LE(chi2All(sc).first, chi2Before);
  o.maxMillis = 1e6;  // all of them fit
  const BaReport rep2 = ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam, o);
  EXPECT_FALSE(rep2.interrupted);
}

TEST(SlamBa, FixedCamerasAndPointsDoNotMove) {
  Scene sc = makeScene({});
  sc.cams[3].fixed = true;
  for (int j = 0; j < 300; j += 15) sc.pts[j].fixed = true;
  const Scene start = sc;
  BundleAdjuster ba;
  ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam);
  for (size_t i = 0; i < sc.cams.size(); ++i) {
    const bool same = sc.cams[i].Tcw.matrix() == start.cams[i].Tcw.matrix();
    EXPECT_EQ(same, sc.cams[i].fixed) << "camera " << i;
  }
  for (size_t j = 0; j < sc.pts.size(); ++j) {
    const bool same = sc.pts[j].Xw == start.pts[j].Xw;
    EXPECT_EQ(same, sc.pts[j].fixed) << "point " << j;
  }
}

TEST(SlamBa, NothingFixedHoldsTheGaugeWithCameraZero) {
  Scene sc = makeScene({});
  sc.cams[0].fixed = false;
  const SE3 T0 = sc.cams[0].Tcw;
  BundleAdjuster ba;
  const BaHessian h = ba.hessian(sc.cams, sc.pts, sc.obs, sc.cam);
  EXPECT_EQ(h.cameras.size(), sc.cams.size() - 1);
  EXPECT_EQ(h.cameras.front(), 1);
  ba.optimize(sc.cams, sc.pts, sc.obs, sc.cam);
  EXPECT_TRUE(sc.cams[0].Tcw.matrix() == T0.matrix());
  EXPECT_FALSE(sc.cams[0].fixed);
  EXPECT_LT(errors(sc).camMaxMm, 8.0);
}

// No thread may start after start-up. A dense 300 x 300 system is one CHOLMOD would factorise
// supernodally, with OpenMP threads (CHOLMOD_AUTO did, on the first BA of 20 keyframes): held
// simplicial, it starts none. (Small on purpose: this also runs under the sanitizers.)
// Mono observations only: the scene's scale is free, and a window shrunk by 10 % about the fixed
// camera fits them as well as the truth. Relative-pose terms between consecutive cameras (what the
// wheel odometry gives the local BA) bring the scale back; without them it stays shrunk.
TEST(SlamBa, RelativePoseTermsHoldTheScaleMonoObservationsCannot) {
  SceneSpec spec;
  spec.stereoFraction = 0;
  Scene sc = makeScene(spec, 0, 0, 0);
  const Vec3 C0 = centre(sc.truthCams[0].Tcw);
  for (std::size_t i = 1; i < sc.cams.size(); ++i) {
    const SE3& T = sc.truthCams[i].Tcw;
    sc.cams[i].Tcw.translation() = -T.linear() * (C0 + 0.9 * (centre(T) - C0));
  }
  for (std::size_t j = 0; j < sc.pts.size(); ++j) sc.pts[j].Xw = C0 + 0.9 * (sc.truthPts[j].Xw - C0);
  std::vector<PoseGraphEdge> odometry;
  Vec6 sigma;
  sigma << 0.005, 0.005, 0.005, 0.003, 0.003, 0.003;
  for (std::size_t i = 0; i + 1 < sc.cams.size(); ++i) {
    odometry.push_back({static_cast<int>(i), static_cast<int>(i + 1),
                        sc.truthCams[i].Tcw * sc.truthCams[i + 1].Tcw.inverse(),
                        sigma.cwiseAbs2().cwiseInverse().asDiagonal()});
  }
  const auto scale = [&](const std::vector<BaCamera>& cams) {  // mean distance from camera 0, against the truth
    double ratio = 0;
    for (std::size_t i = 1; i < cams.size(); ++i)
      ratio += (centre(cams[i].Tcw) - C0).norm() / (centre(sc.truthCams[i].Tcw) - C0).norm();
    return ratio / static_cast<double>(cams.size() - 1);
  };
  BundleAdjuster ba;
  std::vector<BaCamera> cams = sc.cams;
  std::vector<BaPoint> pts = sc.pts;
  std::vector<BaObservation> obs = sc.obs;
  ba.optimize(cams, pts, obs, sc.cam, {}, nullptr, &odometry);
  EXPECT_NEAR(scale(cams), 1.0, 0.01);
  // Control: the same window without the terms keeps its wrong scale.
  cams = sc.cams;
  pts = sc.pts;
  obs = sc.obs;
  ba.optimize(cams, pts, obs, sc.cam);
  EXPECT_LT(scale(cams), 0.95);
}

TEST(SlamCholmod, StartsNoThread) {
  auto threads = [] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
    return n;
  };
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd M(300, 300);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = g(rng);
  const Eigen::MatrixXd A = M * M.transpose() / 300.0 + Eigen::MatrixXd::Identity(300, 300);
  const std::size_t before = threads();
  CholmodFactor f;
  ASSERT_TRUE(f.factorize(SparseMatrixd(A.sparseView())));
  Eigen::VectorXd x;
  ASSERT_TRUE(f.solve(Eigen::VectorXd::Ones(300), x));
  EXPECT_EQ(threads(), before);
}

TEST(SlamCholmod, LogDeterminantMatchesEigenAndDoesNotOverflow) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd M(50, 50);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = g(rng);
  const Eigen::MatrixXd A = M * M.transpose() + 5 * Eigen::MatrixXd::Identity(50, 50);
  const SparseMatrixd As = A.sparseView();
  CholmodFactor f;
  ASSERT_TRUE(f.factorize(As));
  const double eigen = std::log(A.determinant());
  std::printf("[ logdet 50x50 ] cholmod %.12f, Eigen log(det) %.12f\n", f.logDeterminant(), eigen);
  EXPECT_NEAR(f.logDeterminant(), eigen, 1e-9 * std::abs(eigen));
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(50, -1, 1), x;
  ASSERT_TRUE(f.solve(b, x));
  EXPECT_LT((A * x - b).norm(), 1e-10);

  // Larger and dense (where CHOLMOD would choose supernodal; it is held simplicial: no OpenMP threads).
  Eigen::MatrixXd M2(300, 300);
  for (Eigen::Index i = 0; i < M2.size(); ++i) M2.data()[i] = g(rng);
  const Eigen::MatrixXd A2 = M2 * M2.transpose() / 300.0 + Eigen::MatrixXd::Identity(300, 300);
  CholmodFactor f2;
  ASSERT_TRUE(f2.factorize(SparseMatrixd(A2.sparseView())));
  const double eigen2 = std::log(A2.determinant());
  std::printf("[ logdet 300x300 ] cholmod %.12f, Eigen log(det) %.12f\n", f2.logDeterminant(), eigen2);
  EXPECT_NEAR(f2.logDeterminant(), eigen2, 1e-9 * std::abs(eigen2));

  // A path-graph Laplacian + I, n = 2000: eigenvalues 3 - 2 cos(k pi / n), det ~ e^1900.
  const int n = 2000;
  std::vector<Eigen::Triplet<double, int>> t;
  for (int i = 0; i < n; ++i) {
    const double degree = (i == 0 || i == n - 1) ? 1 : 2;
    t.emplace_back(i, i, 1 + degree);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1), t.emplace_back(i + 1, i, -1);
  }
  SparseMatrixd L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  L.makeCompressed();
  double exact = 0;
  for (int k = 0; k < n; ++k) exact += std::log(3 - 2 * std::cos(k * kPi / n));
  CholmodFactor big;
  ASSERT_TRUE(big.factorize(L));
  std::printf("[ logdet 2000x2000 path Laplacian + I ] cholmod %.9f, exact %.9f, exp(logdet) = %g\n",
              big.logDeterminant(), exact, std::exp(big.logDeterminant()));
  EXPECT_TRUE(std::isinf(std::exp(exact)));  // det itself overflows a double
  EXPECT_NEAR(big.logDeterminant(), exact, 1e-9 * exact);

  // Same pattern: no new analysis; a different pattern: one.
  SparseMatrixd L2 = L * 2.0;
  ASSERT_TRUE(big.factorize(L2));
  EXPECT_EQ(big.analyses(), 1);
  EXPECT_NEAR(big.logDeterminant(), exact + n * std::log(2.0), 1e-9 * exact);
  ASSERT_TRUE(big.factorize(As));
  EXPECT_EQ(big.analyses(), 2);

  // Not positive definite: refused, and no stale answers.
  SparseMatrixd indefinite = L;
  indefinite.coeffRef(7, 7) = -5;
  EXPECT_FALSE(big.factorize(indefinite));
  EXPECT_TRUE(std::isnan(big.logDeterminant()));
  Eigen::VectorXd y;
  EXPECT_FALSE(big.solve(Eigen::VectorXd::Ones(n), y));
}

}  // namespace
}  // namespace explorb::slam
