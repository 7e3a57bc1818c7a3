#pragma once
// The nav library's vocabulary. Everything is in the map frame (the frame the pose estimate is
// given in): metres, radians, yaw counter-clockwise from +x. The lidar is mounted at the centre of
// base_link, facing forward, so a scan's angle 0 is the robot's heading.
namespace explorb::mapping {

struct Point {
  double x{0}, y{0};  // m, map frame
};

struct Pose2 {
  double x{0}, y{0};  // m, base_link in map
  double yaw{0};      // rad
};

// A view of one lidar scan (LaserScan semantics): beam i is at angleMin + i * angleIncrement in the
// robot frame. Ranges outside [rangeMin, rangeMax), inf or NaN carry no return. The buffer belongs
// to the caller and need only live for the call it is passed to.
struct Scan {
  double angleMin{0}, angleIncrement{0};  // rad
  double rangeMin{0}, rangeMax{0};        // m
  const float* ranges{nullptr};           // m, `count` of them
  int count{0};
};

struct Velocity {
  double v{0};  // m/s forward
  double w{0};  // rad/s counter-clockwise
};

}  // namespace explorb::mapping
