#pragma once
// Follows a Path with a differential base: pure pursuit on a look-ahead point, turning in place when
// the heading error is large, speed and acceleration limits, slowing down towards the end.
//
// Progress along the path is an arc length that only moves forward, found by walking ahead of it
// (within `searchWindow`) to the first local minimum of the distance to the robot. A global or
// windowed nearest-point search is not enough on a path that doubles back on itself (out along a
// corridor and back): the way back lies as near as the way out, the nearest point jumps to it and
// the look-ahead with it (sim_bridge's PathFollower and many pure-pursuit codes have that bug).
// Where the path turns back towards the robot within the look-ahead (a cusp: the far end of the way
// out), the look-ahead point stops at the turning point until the robot is there, so that the way
// out is driven to its end, then the robot turns in place; a look-ahead measured along the path
// would otherwise fall onto the robot itself there and it would stall.
//
// Safety on the latest scan: a return closer than footprintRadius + stopDistance + v^2 / (2 a) in
// the sector around the direction of motion zeroes forward motion at once (turning in place stays
// allowed) and sets blocked(). No clock: the caller passes dt. Never allocates.
#include <array>

#include "firmware_app/navigation/Path.hpp"
#include "firmware_app/mapping/Types.hpp"

namespace explorb::navigation {

struct TrackerOptions {
  double maxLinear{0.2};        // m/s
  double maxAngular{0.5};       // rad/s
  double maxLinearAccel{0.7};   // m/s^2, both ways in normal tracking (stops for safety are immediate)
  double maxAngularAccel{0.7};  // rad/s^2
  double lookahead{0.4};        // m of path ahead of the progress point
  // Corners are driven as arcs, turning in place only for a heading error above 100 deg: a robot
  // that stopped and turned on the spot next to a white wall (the house's route) gave the visual
  // SLAM too little to track and it slipped 13 cm (ATE 6-8 cm over the loop); arcs keep texture
  // and parallax in view (ATE 0.9 cm).
  double turnInPlace{1.75};       // rad of heading error above which v = 0 (100 deg: a 90 deg corner is an arc) ...
  double turnInPlaceExit{0.6};    // ... until it is below this (hysteresis)
  double headingGain{1.5};        // rad/s per rad when turning in place
  double goalTolerance{0.28};     // m
  double slowdown{0.5};           // m of path before the end over which v falls ...
  double minApproach{0.25};       // ... to this fraction of maxLinear
  double searchWindow{1.0};       // m ahead of the progress point searched for the robot's projection
  double searchStep{0.05};        // m between the samples of that search
  double searchHysteresis{0.05};  // m the distance may rise above its minimum before the search stops
  double cuspTolerance{0.1};      // m from a cusp at which the robot counts as having reached it
  // Safety stop.
  double footprintRadius{0.15};  // m
  double stopDistance{0.12};     // m kept free ahead of the footprint, before braking distance
  double safetySector{0.6};      // rad either side of the direction of motion
};

class PathTracker {
 public:
  explicit PathTracker(const TrackerOptions& options = {});

  // Copies `path` (at least one point); progress restarts at its start; the ramps keep their state.
  void setPath(const Path& path);
  // No path: update() commands zero. Ramps keep their state.
  void clearPath();
  // The base was stopped by someone else: the ramps restart from zero.
  void stop();

  // The command for `pose` after `dt_s` since the last one. `scan` (nullable: no safety check) is the
  // latest scan, taken at `pose`.
  [[nodiscard]] Velocity update(const Pose2& pose, const Scan* scan, double dt_s);

  [[nodiscard]] bool hasPath() const noexcept { return size_ > 0; }
  [[nodiscard]] bool done() const noexcept { return done_; }        // within goalTolerance of the end
  [[nodiscard]] bool blocked() const noexcept { return blocked_; }  // the last update stopped for an obstacle
  [[nodiscard]] double progress() const noexcept { return s_; }     // m along the path
  [[nodiscard]] double length() const noexcept { return size_ > 0 ? arc_[static_cast<std::size_t>(size_ - 1)] : 0.0; }
  [[nodiscard]] double remaining() const noexcept { return length() - s_; }
  [[nodiscard]] Point lookaheadPoint() const noexcept { return target_; }
  [[nodiscard]] Velocity last() const noexcept { return last_; }
  [[nodiscard]] const TrackerOptions& options() const noexcept { return options_; }

 private:
  [[nodiscard]] Point pointAt(double s, int& segment) const noexcept;
  void advanceProgress(Point p);
  [[nodiscard]] double lookaheadS(Point p, bool& cusp) const noexcept;
  [[nodiscard]] bool obstacleAhead(const Scan& scan, double v) const noexcept;
  [[nodiscard]] Velocity ramp(Velocity want, double dt) const noexcept;

  TrackerOptions options_;
  std::array<Point, Path::kCapacity> points_{};
  std::array<double, Path::kCapacity> arc_{};  // arc length at each point, m
  int size_{0};
  double s_{0};     // progress, m; never decreases for one path
  int segment_{0};  // the segment holding s_
  Point target_{};
  bool turning_{false};
  bool done_{false};
  bool blocked_{false};
  Velocity last_{};
};

}  // namespace explorb::navigation
