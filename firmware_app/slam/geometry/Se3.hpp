#pragma once
// Rigid motions for the SLAM: Eigen isometries, perturbed on the left by a twist xi = (omega, v)
// (rotation first, as the reprojection Jacobians here are written): T <- exp(xi) T.
#include <Eigen/Geometry>

namespace explorb::slam {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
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
    const double a = std::sin(theta) / theta, b = (1 - std::cos(theta)) / (theta * theta), c = (1 - a) / (theta * theta);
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

}  // namespace explorb::slam
