#pragma once
// Follows a polyline with a differential base: pure pursuit on a look-ahead point, turning in
// place first when the heading error is large (so the robot never sweeps wide into furniture),
// slowing down for turns and for the last waypoint. Pure function of pose and path: no clock.
#include <cstddef>
#include <vector>

#include "sim_bridge/simulator/motion/PathPlanner.hpp"
#include "sim_bridge/simulator/world/BasePose.hpp"

namespace explorb::sim {

struct FollowerOptions {
  double maxLinear{0.2}, maxAngular{0.5};  // the paper's limits
  double lookahead{0.35};                  // m
  double turnInPlace{0.6};                 // rad of heading error above which v = 0
  double headingGain{1.5};                 // rad/s per rad
  double goalTolerance{0.08};              // m
};

struct VelocityCmd {
  double v{0}, w{0};
};

class PathFollower {
 public:
  explicit PathFollower(std::vector<Point2> path, const FollowerOptions& options = {});
  // The command for the current pose; done() once the last point is reached.
  VelocityCmd update(const BasePose& pose);
  [[nodiscard]] bool done() const noexcept { return done_; }
  // Path length still to go from the projection of the last pose, m.
  [[nodiscard]] double remaining() const noexcept { return remaining_; }

 private:
  std::vector<Point2> path_;
  FollowerOptions options_;
  std::size_t segment_{0};  // the segment the robot was last projected on (never goes back)
  bool done_{false};
  double remaining_{0};
};

}  // namespace explorb::sim
