#include "firmware_app/tasks/MapFrame.hpp"

#include <cmath>

namespace explorb::app {

slam::SE3 cameraInBase(const CameraMount& mount) noexcept {
  // The optical frame's axes in the base frame: x right = -y, y down = -z, z forward = x (REP 103).
  slam::SE3 Tbc = slam::SE3::Identity();
  Tbc.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Tbc.translation() = Eigen::Vector3d(mount.forward, 0, mount.height);
  return Tbc;
}

slam::SE3 mapFromSlam(const CameraMount& mount, const mapping::Pose2& origin) noexcept {
  slam::SE3 Tmb0 = slam::SE3::Identity();
  Tmb0.linear() = Eigen::AngleAxisd(origin.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Tmb0.translation() = Eigen::Vector3d(origin.x, origin.y, 0);
  return Tmb0 * cameraInBase(mount);
}

slam::SE3 baseInMap(const slam::SE3& Twc, const CameraMount& mount, const mapping::Pose2& origin) noexcept {
  return mapFromSlam(mount, origin) * Twc * cameraInBase(mount).inverse();
}

mapping::Pose2 basePose(const slam::SE3& Twc, const CameraMount& mount, const mapping::Pose2& origin) noexcept {
  const slam::SE3 Tmb = baseInMap(Twc, mount, origin);
  return {Tmb.translation().x(), Tmb.translation().y(), std::atan2(Tmb.linear()(1, 0), Tmb.linear()(0, 0))};
}

}  // namespace explorb::app
