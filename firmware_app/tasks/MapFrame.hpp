#pragma once
// The map frame (REP 105 "map": the world's, in which the route and the start pose are given) and
// the SLAM's world (its first camera's optical frame, taken with the base at the origin pose).
// Every pose that leaves the robot (rt/explorb/state, rt/explorb/pose_graph, the run folder) is in
// the map.
#include "firmware_app/mapping/DepthScan.hpp"
#include "firmware_app/mapping/Types.hpp"
#include "firmware_app/slam/geometry/RgbdCamera.hpp"
#include "firmware_app/slam/geometry/Se3.hpp"

namespace explorb::app {

// Camera to base: mounted level, `forward` ahead of and `height` above the base centre.
struct CameraMount {
  double forward{0.20}, height{0.21};
};
// The RGB-D camera as the depth scan sees it (mapping/DepthScan): its intrinsics, mounted as `mount`.
[[nodiscard]] inline mapping::DepthCamera depthCameraOf(const slam::RgbdCamera& cam,
                                                        const CameraMount& mount) noexcept {
  return {cam.fx, cam.fy, cam.cx, cam.cy, mount.forward, mount.height};
}
// The camera's optical frame in base_link.
[[nodiscard]] slam::SE3 cameraInBase(const CameraMount& mount) noexcept;
// The SLAM's world in the map, for the base at `origin` when the SLAM started: camera poses
// (Twc) in the SLAM's world to the map.
[[nodiscard]] slam::SE3 mapFromSlam(const CameraMount& mount, const mapping::Pose2& origin) noexcept;
// base_link in map from the SLAM's camera pose.
[[nodiscard]] slam::SE3 baseInMap(const slam::SE3& Twc, const CameraMount& mount,
                                  const mapping::Pose2& origin) noexcept;
[[nodiscard]] mapping::Pose2 basePose(const slam::SE3& Twc, const CameraMount& mount,
                                      const mapping::Pose2& origin) noexcept;

}  // namespace explorb::app
