#include "firmware_app/slam/optim/BundleAdjuster.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "firmware_app/slam/optim/BaSystem.hpp"
#include "firmware_app/slam/optim/Marquardt.hpp"

namespace explorb::slam {
namespace {

struct Cost {
  double value{0};
  int behind{0};  // active observations behind their camera (excluded from value)
};

double threshold(const Observation& o, const BaOptions& opt) { return o.stereo ? opt.chi2Stereo : opt.chi2Mono; }

// information x |r|^2, or a negative number if the point is behind the camera.
double chi2(const RgbdCamera& cam, const SE3& Tcw, const Vec3& Xw, const Observation& o) {
  const Vec3 Xc = Tcw * Xw;
  if (Xc.z() <= 1e-6) return -1;  // as Reprojection.hpp's inFront
  Vec3 r = o.z - cam.project(Xc);
  if (!o.stereo) r.z() = 0;
  return r.squaredNorm() * o.information;
}

Cost evaluate(const RgbdCamera& cam, const std::vector<SE3>& Tcw, const std::vector<Vec3>& Xw,
              const std::vector<BaObservation>& obs, const std::vector<char>& active, bool robust,
              const BaOptions& opt) {
  Cost c;
  for (size_t k = 0; k < obs.size(); ++k) {
    if (!active[k]) continue;
    const BaObservation& o = obs[k];
    const double e2 = chi2(cam, Tcw[static_cast<size_t>(o.camera)], Xw[static_cast<size_t>(o.point)], o.obs);
    if (e2 < 0) {
      ++c.behind;
      continue;
    }
    const double d2 = threshold(o.obs, opt);
    c.value += robust && e2 > d2 ? 2 * std::sqrt(d2 * e2) - d2 : e2;  // Huber
  }
  return c;
}

// The relative-pose terms' cost, e^T Info e each.
double relativeCost(const std::vector<SE3>& Tcw, const std::vector<PoseGraphEdge>* relative) {
  if (relative == nullptr) return 0;
  double c = 0;
  for (const PoseGraphEdge& e : *relative) {
    if (e.i < 0 || e.j < 0 || e.i == e.j || static_cast<size_t>(std::max(e.i, e.j)) >= Tcw.size()) continue;
    c += poseGraphEdgeChi2(Tcw[static_cast<size_t>(e.i)], Tcw[static_cast<size_t>(e.j)], e);
  }
  return c;
}

bool indicesValid(const BaObservation& o, size_t ncams, size_t npts) {
  return o.camera >= 0 && static_cast<size_t>(o.camera) < ncams && o.point >= 0 && static_cast<size_t>(o.point) < npts;
}

// Camera 0 holds the gauge only when the caller fixed nothing at all.
int gaugeCamera(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts) {
  const bool any = std::any_of(cams.begin(), cams.end(), [](const BaCamera& c) { return c.fixed; }) ||
                   std::any_of(pts.begin(), pts.end(), [](const BaPoint& p) { return p.fixed; });
  return any || cams.empty() ? -1 : 0;
}

std::vector<char> inliers(const std::vector<BaObservation>& obs, size_t ncams, size_t npts) {
  std::vector<char> a(obs.size());
  for (size_t k = 0; k < obs.size(); ++k) a[k] = obs[k].inlier && indicesValid(obs[k], ncams, npts);
  return a;
}

// Indexes the inlier observations of the problem and linearises it at its current estimate.
void linearizeAt(BaSystem& sys, const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts,
                 const std::vector<BaObservation>& obs, const RgbdCamera& cam, const BaWeights& w) {
  std::vector<SE3> Tcw(cams.size());
  std::vector<Vec3> Xw(pts.size());
  for (size_t i = 0; i < cams.size(); ++i) Tcw[i] = cams[i].Tcw;
  for (size_t i = 0; i < pts.size(); ++i) Xw[i] = pts[i].Xw;
  sys.setup(cams, pts, obs, inliers(obs, cams.size(), pts.size()), gaugeCamera(cams, pts));
  sys.linearize(cam, Tcw, Xw, obs, w);
}

}  // namespace

BundleAdjuster::BundleAdjuster() : system_(std::make_unique<BaSystem>()) {}
BundleAdjuster::~BundleAdjuster() = default;

int BundleAdjuster::analyses() const noexcept { return system_->analyses(); }

BaReport BundleAdjuster::optimize(std::vector<BaCamera>& cams, std::vector<BaPoint>& pts,
                                  std::vector<BaObservation>& obs, const RgbdCamera& cam, const BaOptions& o,
                                  const std::atomic<bool>* stop, const std::vector<PoseGraphEdge>* relative) {
  const auto t0 = std::chrono::steady_clock::now();
  BaReport report;
  BaSystem& sys = *system_;
  const int gauge = gaugeCamera(cams, pts);
  std::vector<SE3> Tcw(cams.size()), TcwTry;
  std::vector<Vec3> Xw(pts.size()), XwTry;
  for (size_t i = 0; i < cams.size(); ++i) Tcw[i] = cams[i].Tcw;
  for (size_t i = 0; i < pts.size(); ++i) Xw[i] = pts[i].Xw;
  const std::vector<char> given = inliers(obs, cams.size(), pts.size());
  std::vector<char> active = given;
  report.initialChi2 = evaluate(cam, Tcw, Xw, obs, active, false, o).value;

  Eigen::VectorXd dc, dp;
  auto phase = [&](int iterations, bool robust) {
    if (iterations <= 0) return;
    sys.setup(cams, pts, obs, active, gauge, relative);
    const BaWeights weights{robust, o.chi2Stereo, o.chi2Mono};
    double lambda = o.initialLambda;
    Cost current = evaluate(cam, Tcw, Xw, obs, active, robust, o);
    current.value += relativeCost(Tcw, relative);
    const auto sinceStart = [&] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    for (int it = 0; it < iterations; ++it) {
      // With a time limit: no iteration that would end after it, judged by the mean so far.
      const double elapsed = sinceStart();
      const bool late = o.maxMillis > 0 && report.iterations > 0 && elapsed + elapsed / report.iterations > o.maxMillis;
      if (late || (stop != nullptr && stop->load(std::memory_order_acquire))) {
        report.interrupted = true;
        return;
      }
      sys.linearize(cam, Tcw, Xw, obs, weights);
      ++report.iterations;
      bool accepted = false;
      double decrease = 0;
      double tryMs = 0;  // one damped solve and its evaluation
      for (int tries = 0; tries < marquardt::kMaxTries && !accepted; ++tries) {
        // A step refused costs a solve more: not one that would end after the limit either.
        const double before = sinceStart();
        if (tries > 0 && o.maxMillis > 0 && before + tryMs > o.maxMillis) {
          report.interrupted = true;
          return;
        }
        if (sys.solve(lambda, dc, dp)) {
          TcwTry = Tcw;
          XwTry = Xw;
          for (size_t i = 0; i < sys.cameras().size(); ++i) {
            SE3& T = TcwTry[static_cast<size_t>(sys.cameras()[i])];
            T = leftUpdate(dc.segment<6>(static_cast<Eigen::Index>(6 * i)), T);
          }
          for (size_t i = 0; i < sys.points().size(); ++i)
            XwTry[static_cast<size_t>(sys.points()[i])] += dp.segment<3>(static_cast<Eigen::Index>(3 * i));
          Cost next = evaluate(cam, TcwTry, XwTry, obs, active, robust, o);
          next.value += relativeCost(TcwTry, relative);
          if (next.behind <= current.behind && next.value < current.value) {
            decrease = (current.value - next.value) / std::max(current.value, 1e-300);
            std::swap(Tcw, TcwTry);
            std::swap(Xw, XwTry);
            current = next;
            lambda = std::max(lambda / 10, 1e-12);
            accepted = true;
            break;
          }
        }
        lambda *= 10;
        tryMs = std::max(tryMs, sinceStart() - before);
      }
      if (!accepted || decrease < 1e-12) break;  // converged
    }
  };

  phase(o.iterations, o.robust);
  if (!report.interrupted && o.refineIterations > 0) {
    for (size_t k = 0; k < obs.size(); ++k) {
      if (!active[k]) continue;
      const double e2 =
          chi2(cam, Tcw[static_cast<size_t>(obs[k].camera)], Xw[static_cast<size_t>(obs[k].point)], obs[k].obs);
      active[k] = e2 >= 0 && e2 <= threshold(obs[k].obs, o);
    }
    phase(o.refineIterations, o.robustRefine);
  }

  for (size_t i = 0; i < cams.size(); ++i) cams[i].Tcw = Tcw[i];
  for (size_t i = 0; i < pts.size(); ++i) pts[i].Xw = Xw[i];
  // Every observation given as an inlier is re-classified at the result (ORB-SLAM2 does the same
  // before erasing the outliers from the map), including those the second phase excluded.
  for (size_t k = 0; k < obs.size(); ++k) {
    if (!given[k]) continue;
    BaObservation& ob = obs[k];
    const double e2 = chi2(cam, Tcw[static_cast<size_t>(ob.camera)], Xw[static_cast<size_t>(ob.point)], ob.obs);
    ob.inlier = e2 >= 0 && e2 <= threshold(ob.obs, o);
    if (ob.inlier) {
      ++report.inliers;
      report.dimensions += ob.obs.stereo ? 3 : 2;
      report.finalChi2 += e2;
    } else {
      ++report.outliers;
    }
  }
  report.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

BaHessian BundleAdjuster::hessian(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts,
                                  const std::vector<BaObservation>& obs, const RgbdCamera& cam, bool dense, bool robust,
                                  const BaOptions& o) {
  BaSystem& sys = *system_;
  linearizeAt(sys, cams, pts, obs, cam, BaWeights{robust, o.chi2Stereo, o.chi2Mono});
  sys.assemble(0);
  BaHessian h;
  h.cameras = sys.cameras();
  h.points = sys.points();
  h.reduced = sys.reducedUpper().selfadjointView<Eigen::Upper>();
  h.reduced.makeCompressed();
  h.reducedGradient = -sys.reducedRhs();
  if (dense) sys.dense(h.H, h.b);
  return h;
}

Eigen::VectorXd BundleAdjuster::step(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts,
                                     const std::vector<BaObservation>& obs, const RgbdCamera& cam, double lambda,
                                     bool robust, const BaOptions& o) {
  BaSystem& sys = *system_;
  linearizeAt(sys, cams, pts, obs, cam, BaWeights{robust, o.chi2Stereo, o.chi2Mono});
  Eigen::VectorXd dc, dp;
  if (!sys.solve(lambda, dc, dp)) return {};
  Eigen::VectorXd x(dc.size() + dp.size());
  x << dc, dp;
  return x;
}

}  // namespace explorb::slam
