#pragma once
// Rigid alignment of 3-D-3-D correspondences: the weighted least-squares motion (Horn / Umeyama
// without scale) and RANSAC over minimal 3-point samples. With depth, loop verification and
// relocalisation match map points to points back-projected from the current frame, and the rigid
// motion between them is what is checked. (The trajectory error, drivers/formats/Ate, uses Eigen::umeyama:
// unweighted, and off-board tools stand on the floor without the SLAM.)
//
// Umeyama (1991) without scale: with the weighted centroids mu_a, mu_b and the cross-covariance
// C = sum w_i (b_i - mu_b)(a_i - mu_a)^T = U S V^T, R = U diag(1, 1, det(U V^T)) V^T (the det fix:
// a rotation, never a reflection), t = mu_b - R mu_a.
#include <cstdint>
#include <optional>
#include <vector>

#include "firmware_app/slam/geometry/Se3.hpp"

namespace explorb::slam {

// The Umeyama minimiser itself, unique or not. `unique` is false when fewer than 3 points have a
// positive weight or the cross-covariance has rank < 2 (collinear or coincident points, in a or
// in b: second singular value <= 1e-10 of the first); T is then still one of the minimisers (any
// rotation about the line fits collinear points equally well), which is all the trajectory error
// needs. Sizes that differ (a, b, weights) or no point of positive weight: identity, points = 0.
struct RigidFit {
  SE3 T{SE3::Identity()};
  bool unique{false};
  int points{0};  // correspondences with a positive weight
};
[[nodiscard]] RigidFit fitRigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                const std::vector<double>* weights = nullptr);

// T minimising sum w_i |T a_i - b_i|^2 (rotation and translation, no scale; Umeyama with det fix);
// nullopt if < 3 points or degenerate (collinear): fitRigid when unique. Weights >= 0 (null: all 1).
[[nodiscard]] std::optional<SE3> alignRigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                            const std::vector<double>* weights = nullptr);

struct RigidRansacOptions {
  int maxIterations{300};    // samples drawn at most (degenerate ones included)
  double probability{0.99};  // of drawing at least one all-inlier sample, for the adaptive count
  int minInliers{20};
  std::uint32_t seed{1};
  // m: the inliers' b points must not lie on one plane thinner than this (the root of the smallest
  // eigenvalue of their covariance). On a plane (a textured floor) a motion along it maps the
  // plane onto itself and repeated texture makes it fit: the motion is then not determined by
  // geometry at all. 0: no check.
  double minThickness{0};
};

struct RigidRansacResult {
  bool found{false};
  SE3 T{SE3::Identity()};    // b ~ T a
  std::vector<char> inlier;  // per correspondence, for T (also when not found)
  int inliers{0};
  int iterations{0};    // samples drawn
  double thickness{0};  // of the inliers' b points (see minThickness)
};

// RANSAC over minimal 3-point samples; correspondence i is an inlier if |T a_i - b_i|^2 <= maxSquaredError[i]
// (per point: the callers scale it with depth noise). A sample is drawn without repetition from
// std::mt19937(seed) (deterministic for a seed on every platform) and skipped, before any fit, if
// its triangle is nearly degenerate (sine of its angle at the first point < 0.1, in a or in b) or a
// pair's distances differ by more than the two points' tolerances allow (sqrt m_i + sqrt m_j:
// a rigid motion keeps distances, so the two cannot both be inliers). The best model (most
// inliers; the first on ties) is refit on its inliers by alignRigid weighted by 1 / maxSquaredError
// (the tolerances are chi-square times the variance: inverse-variance weights) and the inliers
// recounted; the refit is kept unless it has fewer inliers. found if inliers >= minInliers.
// Early exit by the usual adaptive count log(1 - p) / log(1 - w^3), w the best inlier ratio so far.
// With minThickness, found also needs the inliers to be that thick.
// Sizes that differ, or fewer than 3 correspondences: not found, no iteration.
[[nodiscard]] RigidRansacResult ransacRigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                                            const std::vector<double>& maxSquaredError,
                                            const RigidRansacOptions& o = {});

}  // namespace explorb::slam
