#pragma once
// Local bundle adjustment over SE(3) camera poses and 3-D points (issue 6), ORB-SLAM2's recipe:
// Levenberg-Marquardt for `iterations`, then every observation failing the chi-square test
// (7.815 for a 3-dof RGB-D observation (u, v, u_r), 5.991 for a 2-dof one) or behind its camera
// is excluded, then `refineIterations` more; Huber kernel with delta^2 = the same thresholds.
//
// The solver is the project's own: the normal equations J^T W J dx = -J^T W r (W = information x
// Huber weight) are reduced to the cameras by the Schur complement (the 3x3 point blocks inverted),
// the reduced camera system S = U - W V^-1 W^T is factorised by CHOLMOD (symbolic analysis once
// per phase: the pattern is fixed), the points back-substituted. LM damping (Marquardt):
// every diagonal entry H_ii += lambda * max(H_ii, 1e-6); a step is accepted if the (robust) cost
// decreases and no observed point goes behind its camera (lambda /= 10), else rejected
// (lambda *= 10, up to 10 tries per iteration; none accepted = converged).
//
// Parametrisation as Reprojection.hpp: camera i's twist xi = (omega, v) on the left,
// T_cw <- exp(xi) T_cw (camera frame, rotation first); points X_w <- X_w + dX.
// Hessian layout (shared with the weighted pose graph): free cameras first (6 each, in the order
// of `cams`), free points after (3 each, in the order of `pts`).
//
// Relative-pose terms (optional): a measured motion between two cameras (the wheel odometry
// between consecutive keyframes: OdometryPrior.hpp) with its information adds the pose graph's
// edge error log(T_ij^-1 T_cw,i T_cw,j^-1) and its exact Jacobians (PoseGraphOptimizer.hpp) to
// the cost, U and the (i, j) block of S; no robust kernel on them.
//
// Gauge: fixed cameras (and fixed points) are the caller's choice. If nothing at all is fixed,
// camera 0 is held fixed for the call (its `fixed` flag is left as it is).
#include <atomic>
#include <memory>
#include <vector>

#include "firmware_app/slam/optim/Cholmod.hpp"
#include "firmware_app/slam/optim/PoseGraphOptimizer.hpp"
#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::slam {

struct BaCamera {
  SE3 Tcw{SE3::Identity()};
  bool fixed{false};
};

struct BaPoint {
  Vec3 Xw{0, 0, 0};
  bool fixed{false};
};

struct BaObservation {
  int camera{0};  // index into cams
  int point{0};   // index into pts
  Observation obs;
  bool inlier{true};  // in: use it; out: passed the chi-square test at the result (and in front)
};

struct BaOptions {
  int iterations{5};         // first phase (robust)
  int refineIterations{10};  // second phase, after excluding the outliers; 0: no second phase
  double chi2Stereo{7.815};  // 95 % of chi-square, 3 dof
  double chi2Mono{5.991};    // 95 %, 2 dof
  double initialLambda{1e-3};
  bool robust{true};         // Huber in the first phase
  bool robustRefine{false};  // Huber in the second phase too (ORB-SLAM2 drops the kernel there)
  double maxMillis{0};       // > 0: no iteration (but the first) that would end later, by the mean so far, and no
                             // retry of a refused step that would: interrupted (the estimate is the last accepted one)
};

struct BaReport {
  int iterations{0};      // linearisations, both phases
  double initialChi2{0};  // sum of information x |r|^2 over the observations given as inliers
  double finalChi2{0};    // the same over the final inliers
  int inliers{0};         // final inliers
  int dimensions{0};      // residual rows of the final inliers (3 per stereo, 2 per mono)
  int outliers{0};        // observations given as inliers and flagged as outliers at the end
  bool interrupted{false};
  double millis{0};
};

// The Gauss-Newton system of a problem at its current estimate (no damping).
struct BaHessian {
  std::vector<int> cameras;         // cams index of each free camera, in block order
  std::vector<int> points;          // pts index of each free point, in block order
  SparseMatrixd reduced;            // H_cc - H_cp H_pp^-1 H_cp^T: full symmetric, 6 x 6 blocks
  Eigen::VectorXd reducedGradient;  // b_c - H_cp H_pp^-1 b_p
  // Only when asked (dense: small problems): H = [H_cc H_cp; H_cp^T H_pp], b = J^T W r.
  Eigen::MatrixXd H;
  Eigen::VectorXd b;
};

class BaSystem;

class BundleAdjuster {
 public:
  BundleAdjuster();
  ~BundleAdjuster();
  BundleAdjuster(const BundleAdjuster&) = delete;
  BundleAdjuster& operator=(const BundleAdjuster&) = delete;

  // Optimises the free cameras and points in place and sets every observation's `inlier` flag
  // (observations given with inlier = false, or with an out-of-range index, are ignored).
  // `stop` (may be null) is polled before every iteration: set, the call returns at once with
  // the best estimate so far (never worse than the input) and interrupted = true. `relative`
  // (may be null): relative-pose terms between cameras (indices into cams).
  BaReport optimize(std::vector<BaCamera>& cams, std::vector<BaPoint>& pts, std::vector<BaObservation>& obs,
                    const RgbdCamera& cam, const BaOptions& o = {}, const std::atomic<bool>* stop = nullptr,
                    const std::vector<PoseGraphEdge>* relative = nullptr);

  // The Gauss-Newton Hessian over the inlier observations at the current estimate: information
  // weights only (robust = true adds the Huber weights of o's thresholds), no damping.
  [[nodiscard]] BaHessian hessian(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts,
                                  const std::vector<BaObservation>& obs, const RgbdCamera& cam, bool dense = false,
                                  bool robust = false, const BaOptions& o = {});

  // One LM step for damping lambda (see above) through the Schur complement and CHOLMOD,
  // (dx_cameras, dx_points) in the Hessian's block order; empty if the system is not positive
  // definite. For tests and diagnostics.
  [[nodiscard]] Eigen::VectorXd step(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts,
                                     const std::vector<BaObservation>& obs, const RgbdCamera& cam, double lambda,
                                     bool robust = false, const BaOptions& o = {});

  // Symbolic analyses of the reduced camera system so far (one per phase with a new pattern).
  [[nodiscard]] int analyses() const noexcept;

 private:
  std::unique_ptr<BaSystem> system_;  // the linear system and its CHOLMOD factor, reused across calls
};

}  // namespace explorb::slam
