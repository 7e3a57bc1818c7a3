#pragma once
// The reprojection residual of one observation and its analytic Jacobians, shared by the
// motion-only pose optimisation, the bundle adjustments and the weighted pose graph's Hessian:
//   r = z - pi(T_cw X_w),  z = (u, v, u_r) for a keypoint with depth (3 rows), (u, v) without (2);
//   dr/dxi = -dpi/dXc [-[Xc]x | I3]   (xi = (omega, v): T_cw <- exp(xi) T_cw, camera frame)
//   dr/dXw = -dpi/dXc R_cw.
#include <Eigen/Core>

#include "firmware_app/slam/geometry/RgbdCamera.hpp"

namespace explorb::slam {

struct Observation {
  Vec3 z{0, 0, 0};        // u, v, u_r (u_r unused when !stereo)
  bool stereo{false};     // the keypoint had a valid depth
  double information{1};  // 1 / sigma^2 of its octave
};

struct ReprojectionTerms {
  Vec3 residual;                      // rows beyond dim() are zero
  Eigen::Matrix<double, 3, 6> dPose;  // dr / dxi
  Mat3 dPoint;                        // dr / dXw
  bool inFront{false};                // the point is in front of the camera
  [[nodiscard]] int dim(const Observation& o) const { return o.stereo ? 3 : 2; }
};

[[nodiscard]] inline ReprojectionTerms reprojection(const RgbdCamera& cam, const SE3& Tcw, const Vec3& Xw,
                                                    const Observation& o) {
  ReprojectionTerms t;
  const Vec3 Xc = Tcw * Xw;
  t.inFront = Xc.z() > 1e-6;
  if (!t.inFront) {
    t.residual.setZero();
    t.dPose.setZero();
    t.dPoint.setZero();
    return t;
  }
  t.residual = o.z - cam.project(Xc);
  Mat3 Jpi = cam.projectJacobian(Xc);
  if (!o.stereo) {
    t.residual.z() = 0;
    Jpi.row(2).setZero();
  }
  t.dPose.leftCols<3>() = Jpi * hat(Xc);  // -Jpi * (-[Xc]x)
  t.dPose.rightCols<3>() = -Jpi;
  t.dPoint = -Jpi * Tcw.linear();
  return t;
}

}  // namespace explorb::slam
