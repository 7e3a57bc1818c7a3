#pragma once
// Wheel odometry in the SLAM (issue 9). A wheeled robot knows how far its wheels turned between
// two frames far better than a constant-velocity model guesses it, and a floor of repeating planks
// or a view without depth can pull a purely visual estimate sideways or shrink its scale while
// every match agrees. So, when frames carry the base's odometry:
//   - tracking predicts the pose from the last tracked one by the odometry driven since (through
//     the camera mount Tbc), starts the projection search there, uses the prediction as a prior in
//     the motion-only BA (PoseOptimizer.hpp) and refuses a visual pose whose chi-square against it
//     exceeds the gate;
//   - the local BA ties consecutive keyframes by the odometry between them (BundleAdjuster's
//     relative-pose terms), so the window cannot shrink or slide where its points are weak.
// The information is that of the odometry: a floor per step plus a share of the distance driven
// and the angle turned, and a tight height, roll and pitch (the floor is flat). It is written in
// base_link and moved to the camera with the adjoint, so the mount's lever arm is in it.
#include "firmware_app/slam/optim/PoseOptimizer.hpp"

namespace explorb::slam {

struct OdometryOptions {
  SE3 Tbc{SE3::Identity()};        // the camera (optical frame) in base_link
  double sigmaTranslation{0.003};  // m per prediction, floor
  // A differential drive on a flat indoor floor: 1-2 % of the distance, a few % of the angle
  // (Kobuki-class encoders; a visual scale or heading drift beyond these is the images' error).
  double translationRate{0.02};  // of the distance driven
  double sigmaRotation{0.005};   // rad, floor (the odometry's and the camera's stamps differ by a few ms)
  double rotationRate{0.05};     // of the angle turned
  double sigmaPlane{0.005};      // m and rad: height, roll and pitch
  double gateChi2{22.46};        // 6 dof, 99.9 %
  int coastFrames{30};           // frames the pose may run on odometry alone before LOST (1 s at 30 Hz)
  // A view that has not tracked for bridgeAfterFrames frames but has bridgePoints close keypoints
  // with depth (a part of the building not mapped yet, reached through a sector without texture
  // or depth) starts a keyframe on the dead reckoning, while that is shorter than bridgeDriven and
  // bridgeTurned since the last tracked frame (tracking/Tracker.hpp: the map bridged on the odometry).
  int bridgeAfterFrames{10};
  int bridgePoints{150};
  double bridgeDriven{1.0};    // m
  double bridgeTurned{3.2};    // rad: a half turn in place and a little
  double maxKeyframeGap{2.0};  // m: consecutive keyframes further apart are not tied in the local BA
};

// base_link in the odometry frame.
[[nodiscard]] SE3 planarPose(double x, double y, double yaw) noexcept;

// The camera's motion between two base poses: Tij = camera j in camera i (Tcw_i Tcw_j^-1), with the
// information of the twist error log(Tij^-1 Tcw_i Tcw_j^-1) in camera j's frame. `driven` and
// `turned`: path length (m) and rotation (rad) summed over the odometry between them.
struct OdometryStep {
  SE3 Tij{SE3::Identity()};
  Mat6 information{Mat6::Zero()};
  double sigmaTranslation{0};  // m, of the base's position in the plane (one axis)
};
[[nodiscard]] OdometryStep odometryStep(const SE3& Twb_i, const SE3& Twb_j, double driven, double turned,
                                        const OdometryOptions& o) noexcept;

// The camera pose predicted from `lastTcw` (seen with the base at `lastTwb`) for the base now at
// `Twb`, with its information (tracking's prior).
[[nodiscard]] PosePrior odometryPrior(const SE3& lastTcw, const SE3& lastTwb, const SE3& Twb, double driven,
                                      double turned, const OdometryOptions& o) noexcept;

}  // namespace explorb::slam
