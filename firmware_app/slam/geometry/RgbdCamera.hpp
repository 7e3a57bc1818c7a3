#pragma once
// The RGB-D camera as the SLAM sees it: a pinhole and ORB-SLAM2's "stereo" coordinate
// u_r = u - bf / z, with bf a virtual baseline times fx (SLAM_NOTES: about 40 for a Kinect), so
// a keypoint with depth is one 3-dof observation (u, v, u_r) and one without is 2-dof (u, v).
#include <Eigen/Core>

#include "firmware_app/slam/geometry/Se3.hpp"

namespace explorb::slam {

struct RgbdCamera {
  double fx{525}, fy{525}, cx{319.5}, cy{239.5};
  double bf{40};  // baseline * fx, pixel metres

  // (u, v, u_r) of a point in the camera frame (z > 0).
  [[nodiscard]] Vec3 project(const Vec3& pc) const {
    const double iz = 1.0 / pc.z();
    const double u = fx * pc.x() * iz + cx;
    return {u, fy * pc.y() * iz + cy, u - bf * iz};
  }
  // d(u, v, u_r) / d(pc): the 3x3 derivative of project().
  [[nodiscard]] Mat3 projectJacobian(const Vec3& pc) const {
    const double iz = 1.0 / pc.z(), iz2 = iz * iz;
    Mat3 J;
    J << fx * iz, 0, -fx * pc.x() * iz2, 0, fy * iz, -fy * pc.y() * iz2, fx * iz, 0, -fx * pc.x() * iz2 + bf * iz2;
    return J;
  }
  // The squared 3-D error a point back-projected at depth z may have against the same point
  // elsewhere (RANSAC on depth pairs: loop verification, relocalisation): Kinect-like noise growing
  // with the square of the depth, 2 cm at close range.
  [[nodiscard]] static double depthPointTolerance(double z) {
    const double e = 0.02 + 0.005 * z * z;
    return e * e;
  }
  // The camera-frame point of pixel (u, v) at depth z.
  [[nodiscard]] Vec3 unproject(double u, double v, double z) const { return {(u - cx) * z / fx, (v - cy) * z / fy, z}; }
};

}  // namespace explorb::slam
