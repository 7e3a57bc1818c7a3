#pragma once
// Rigid motions for the SLAM: Eigen isometries, perturbed on the left by a twist xi = (omega, v)
// (rotation first, as the reprojection Jacobians here are written): T <- exp(xi) T.
// exp, its inverse log (the pose graph's edge errors) and the adjoint on twists.
#include <Eigen/Geometry>
#include <cmath>

namespace explorb::slam {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using SE3 = Eigen::Isometry3d;

[[nodiscard]] inline Mat3 hat(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// exp of a twist (omega, v): rotation by Rodrigues, translation through the left Jacobian.
[[nodiscard]] inline SE3 expSE3(const Vec6& xi) {
  const Vec3 w = xi.head<3>(), v = xi.tail<3>();
  const double theta = w.norm();
  const Mat3 W = hat(w);
  Mat3 R, V;
  if (theta < 1e-10) {
    R = Mat3::Identity() + W;
    V = Mat3::Identity() + 0.5 * W;
  } else {
    const double a = std::sin(theta) / theta, b = (1 - std::cos(theta)) / (theta * theta),
                 c = (1 - a) / (theta * theta);
    R = Mat3::Identity() + a * W + b * W * W;
    V = Mat3::Identity() + b * W + c * W * W;
  }
  SE3 T = SE3::Identity();
  T.linear() = R;
  T.translation() = V * v;
  return T;
}

// T with its rotation made orthonormal again. Isometry3d::inverse() transposes the rotation, so
// rounding that products leave in it (the motion model composes a pose with the inverse of another
// on every frame) would otherwise grow geometrically: every composed pose goes through here.
[[nodiscard]] inline SE3 orthonormalised(const SE3& T) {
  SE3 out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}

// The left update T <- exp(xi) T of the optimisers.
[[nodiscard]] inline SE3 leftUpdate(const Vec6& xi, const SE3& T) { return orthonormalised(expSE3(xi) * T); }

// The adjoint of T on twists (omega, v): exp(Ad_T xi) = T exp(xi) T^-1, Ad_T = [R 0; [t]x R R].
[[nodiscard]] inline Mat6 adjointSE3(const SE3& T) {
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = T.linear();
  A.bottomRightCorner<3, 3>() = T.linear();
  A.bottomLeftCorner<3, 3>() = hat(T.translation()) * T.linear();
  return A;
}

// The inverse of SO(3)'s left Jacobian (expSE3's V): I - W/2 + (1/theta^2 - cot(theta/2)/(2 theta)) W^2,
// finite up to theta = pi (cot(pi/2) = 0), by its series below theta = 1e-2 (no cancellation).
[[nodiscard]] inline Mat3 leftJacobianInverseSO3(const Vec3& w) {
  const double theta2 = w.squaredNorm(), theta = std::sqrt(theta2);
  const double d = theta < 1e-2 ? 1.0 / 12 + theta2 / 720 + theta2 * theta2 / 30240
                                : (1 - 0.5 * theta / std::tan(0.5 * theta)) / theta2;
  const Mat3 W = hat(w);
  return Mat3::Identity() - 0.5 * W + d * W * W;
}

// log of a rigid motion, the inverse of expSE3: the twist (omega, v) with |omega| in [0, pi].
// The rotation through its unit quaternion (q and -q are the same rotation: w >= 0 picks the angle
// <= pi), theta = 2 atan2(|q_xyz|, q_w), which stays accurate near 0 and near pi where acos of the
// trace would not; then v = J_l(omega)^-1 t.
[[nodiscard]] inline Vec6 logSE3(const SE3& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  // theta / n = 2 atan2(n, w) / n, which tends to 2 / w (w -> 1) as n -> 0.
  const double scale = n < 1e-12 ? 2 / q.w() : 2 * std::atan2(n, q.w()) / n;
  Vec6 xi;
  xi.head<3>() = scale * q.vec();
  xi.tail<3>() = leftJacobianInverseSO3(xi.head<3>()) * T.translation();
  return xi;
}

}  // namespace explorb::slam
