#pragma once
// Motion-only bundle adjustment: the camera pose that best explains a frame's matches to known
// map points (Gauss-Newton on SE(3), Huber-weighted, information 1/sigma^2 per octave), in rounds
// that re-classify outliers by the chi-square test (ORB-SLAM2's thresholds: 7.815 for 3-dof
// observations, 5.991 for 2-dof). Works in place on caller-owned storage: no allocation.
// An optional prior on the pose (a prediction from wheel odometry, with its information) adds
// the residual log(Tcw Tprior^-1) in the same left-perturbation tangent as the reprojections.
#include <span>

#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::slam {

struct PoseMatch {
  Vec3 Xw;            // the map point, world frame
  Observation obs;    // where the frame saw it
  bool inlier{true};  // in: whether to use it; out: whether it passed the last round's test
};

struct PoseOptimizerOptions {
  int rounds{4};
  int iterations{10};
  double chi2Stereo{7.815};  // 95 % of chi-square, 3 dof
  double chi2Mono{5.991};    // 95 %, 2 dof
};

struct PosePrior {
  SE3 Tcw{SE3::Identity()};
  Mat6 information{Mat6::Zero()};  // (omega, v) of the camera frame
};
// The prior's chi-square at `Tcw`.
[[nodiscard]] double priorChi2(const PosePrior& p, const SE3& Tcw) noexcept;

struct PoseResult {
  SE3 Tcw{SE3::Identity()};
  int inliers{0};
  double chi2{0};  // total over the inliers after the last round
};

[[nodiscard]] PoseResult optimizePose(const RgbdCamera& cam, const SE3& initialTcw, std::span<PoseMatch> matches,
                                      const PoseOptimizerOptions& o = {}, const PosePrior* prior = nullptr) noexcept;

}  // namespace explorb::slam
