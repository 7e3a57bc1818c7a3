#pragma once
// Wheel odometry as tracking's motion prior (issue 9). A wheeled robot knows how far its wheels
// turned between two frames far better than a constant-velocity model guesses it, and a floor of
// repeating planks or a blank wall can pull a purely visual pose a plank's width sideways while
// every match agrees with it. So, when the frame carries the base's odometry:
//   - the pose is predicted from the last visually tracked pose by the odometry driven since
//     (through the camera mount Tbc), and the projection search starts there;
//   - the prediction enters the motion-only BA as a prior (optim/PoseOptimizer.hpp) with the
//     information of the odometry: a floor per step plus a share of the distance driven and the
//     angle turned, and a tight height, roll and pitch (the floor is flat);
//   - a visual pose whose chi-square against the prediction exceeds the gate is a wrong solution.
// The base's uncertainty is written in base_link and moved to the camera with the adjoint, so the
// mount's lever arm (a yaw error moves a camera 0.2 m ahead of the axle sideways) is in it.
#include "firmware_app/slam/optim/PoseOptimizer.hpp"

namespace explorb::slam {

struct OdometryOptions {
  SE3 Tbc{SE3::Identity()};       // the camera (optical frame) in base_link
  double sigmaTranslation{0.003};  // m per prediction, floor
  double translationRate{0.05};    // of the distance driven
  double sigmaRotation{0.005};     // rad, floor (the odometry's and the camera's stamps differ by a few ms)
  double rotationRate{0.1};        // of the angle turned
  double sigmaPlane{0.005};        // m and rad: height, roll and pitch
  double gateChi2{22.46};          // 6 dof, 99.9 %
  int coastFrames{30};             // frames the pose may run on odometry alone before LOST (1 s at 30 Hz)
};

// base_link in the odometry frame.
[[nodiscard]] SE3 planarPose(double x, double y, double yaw) noexcept;

// The camera pose predicted from `lastTcw` (seen with the base at `lastTwb`) for the base now at
// `Twb`, with its information; `driven` and `turned`: path length (m) and rotation (rad) summed
// over the odometry since `lastTwb`.
[[nodiscard]] PosePrior odometryPrior(const SE3& lastTcw, const SE3& lastTwb, const SE3& Twb, double driven, double turned,
                                      const OdometryOptions& o) noexcept;

}  // namespace explorb::slam
