#include "firmware_app/slam/optim/PoseOptimizer.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace explorb::slam {
namespace {

double chi2Of(const ReprojectionTerms& t, const PoseMatch& m) { return t.residual.squaredNorm() * m.obs.information; }

}  // namespace

double priorChi2(const PosePrior& p, const SE3& Tcw) noexcept {
  const Vec6 r = logSE3(Tcw * p.Tcw.inverse());
  return r.dot(p.information * r);
}

PoseResult optimizePose(const RgbdCamera& cam, const SE3& initialTcw, std::span<PoseMatch> matches,
                        const PoseOptimizerOptions& o, const PosePrior* prior) noexcept {
  PoseResult result;
  result.Tcw = initialTcw;
  for (int round = 0; round < o.rounds; ++round) {
    for (int it = 0; it < o.iterations; ++it) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Vec6 b = Vec6::Zero();
      int used = 0;
      for (const PoseMatch& m : matches) {
        if (!m.inlier) continue;
        const ReprojectionTerms t = reprojection(cam, result.Tcw, m.Xw, m.obs);
        if (!t.inFront) continue;
        const double delta2 = m.obs.stereo ? o.chi2Stereo : o.chi2Mono;
        const double e2 = chi2Of(t, m);
        // Huber: weight 1 inside the threshold, delta / |e| outside (iteratively reweighted).
        const double robust = e2 <= delta2 ? 1.0 : std::sqrt(delta2 / e2);
        const double w = m.obs.information * robust;
        H.noalias() += w * t.dPose.transpose() * t.dPose;
        b.noalias() += w * t.dPose.transpose() * t.residual;
        ++used;
      }
      if (used < 3) break;     // under-determined: keep the pose, the caller sees few inliers
      if (prior != nullptr) {  // r = log(Tcw Tprior^-1), dr/dxi = I to first order
        H += prior->information;
        b.noalias() += prior->information * logSE3(result.Tcw * prior->Tcw.inverse());
      }
      const Vec6 step = -H.ldlt().solve(b);
      if (!step.allFinite()) break;
      result.Tcw = leftUpdate(step, result.Tcw);
      if (step.squaredNorm() < 1e-16) break;
    }
    // Re-classify every match (outliers may come back) for the next round and the result.
    result.inliers = 0;
    result.chi2 = 0;
    for (PoseMatch& m : matches) {
      const ReprojectionTerms t = reprojection(cam, result.Tcw, m.Xw, m.obs);
      const double e2 = chi2Of(t, m);
      m.inlier = t.inFront && e2 <= (m.obs.stereo ? o.chi2Stereo : o.chi2Mono);
      if (m.inlier) {
        ++result.inliers;
        result.chi2 += e2;
      }
    }
  }
  return result;
}

}  // namespace explorb::slam
