#pragma once
// Internal to explorb_sim_world: rigid transforms as SDF writes them. An SDF <pose> is
// "x y z roll pitch yaw": a translation and extrinsic X-Y-Z Euler angles, R = Rz(yaw)*Ry(pitch)*Rx(roll).
// A child's pose is relative to its parent's: world = parent * child.
#include <array>
#include <cmath>

#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::sim::detail {

struct Pose {
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major rotation
  std::array<double, 3> t{0, 0, 0};

  static Pose fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
    const double cr = std::cos(roll), sr = std::sin(roll);
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    Pose p;
    p.r = {cy * cp,
           cy * sp * sr - sy * cr,
           cy * sp * cr + sy * sr,
           sy * cp,
           sy * sp * sr + cy * cr,
           sy * sp * cr - cy * sr,
           -sp,
           cp * sr,
           cp * cr};
    p.t = {x, y, z};
    return p;
  }

  // Unit quaternion (x, y, z, w), as SDF 1.9's rotation_format="quat_xyzw" writes it.
  static Pose fromXyzQuat(double x, double y, double z, double qx, double qy, double qz, double qw) {
    const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (n > 0) {
      qx /= n, qy /= n, qz /= n, qw /= n;
    } else {
      qw = 1;
    }
    Pose p;
    p.r = {1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw),     2 * (qx * qz + qy * qw),
           2 * (qx * qy + qz * qw),     1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
           2 * (qx * qz - qy * qw),     2 * (qy * qz + qx * qw),     1 - 2 * (qx * qx + qy * qy)};
    p.t = {x, y, z};
    return p;
  }

  // (*this) * o: first o, then this.
  [[nodiscard]] Pose operator*(const Pose& o) const {
    Pose out;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        out.r[i * 3 + j] = r[i * 3] * o.r[j] + r[i * 3 + 1] * o.r[3 + j] + r[i * 3 + 2] * o.r[6 + j];
      }
      out.t[i] = r[i * 3] * o.t[0] + r[i * 3 + 1] * o.t[1] + r[i * 3 + 2] * o.t[2] + t[i];
    }
    return out;
  }

  // R * (scale (.) v) + t
  [[nodiscard]] Vec3f apply(const Vec3f& v, const std::array<double, 3>& scale = {1, 1, 1}) const {
    const double x = static_cast<double>(v.x) * scale[0];
    const double y = static_cast<double>(v.y) * scale[1];
    const double z = static_cast<double>(v.z) * scale[2];
    return Vec3f{static_cast<float>(r[0] * x + r[1] * y + r[2] * z + t[0]),
                 static_cast<float>(r[3] * x + r[4] * y + r[5] * z + t[1]),
                 static_cast<float>(r[6] * x + r[7] * y + r[8] * z + t[2])};
  }
};

}  // namespace explorb::sim::detail
