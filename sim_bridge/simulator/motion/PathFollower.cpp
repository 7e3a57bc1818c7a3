#include "sim_bridge/simulator/motion/PathFollower.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::sim {
namespace {

double length(Point2 a, Point2 b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace

PathFollower::PathFollower(std::vector<Point2> path, const FollowerOptions& options)
    : path_(std::move(path)), options_(options) {
  done_ = path_.size() < 2;
}

VelocityCmd PathFollower::update(const BasePose& pose) {
  if (done_) return {};
  const Point2 p{pose.x, pose.y};
  // Project onto the current segment; move on while the projection is past its end.
  double along = 0;
  for (;;) {
    const Point2 a = path_[segment_], b = path_[segment_ + 1];
    const double len = length(a, b);
    along = len > 0 ? std::clamp(((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) / len, 0.0, len) : len;
    if (along < len - 1e-6 || segment_ + 2 >= path_.size()) break;
    ++segment_;
  }
  remaining_ = length(path_[segment_], path_[segment_ + 1]) - along;
  for (std::size_t k = segment_ + 1; k + 1 < path_.size(); ++k) remaining_ += length(path_[k], path_[k + 1]);
  const Point2 goal = path_.back();
  if (segment_ + 2 >= path_.size() && length(p, goal) < options_.goalTolerance) {  // a loop's end is its start
    done_ = true;
    return {};
  }
  // The look-ahead point: `lookahead` metres further along the path than the projection.
  double ahead = options_.lookahead + along;
  Point2 target = goal;
  for (std::size_t k = segment_; k + 1 < path_.size(); ++k) {
    const double len = length(path_[k], path_[k + 1]);
    if (ahead <= len) {
      const double t = len > 0 ? ahead / len : 0;
      target = {path_[k].x + t * (path_[k + 1].x - path_[k].x), path_[k].y + t * (path_[k + 1].y - path_[k].y)};
      break;
    }
    ahead -= len;
  }
  const double error = std::remainder(std::atan2(target.y - p.y, target.x - p.x) - pose.yaw, 2 * M_PI);
  VelocityCmd cmd;
  cmd.w = std::clamp(options_.headingGain * error, -options_.maxAngular, options_.maxAngular);
  if (std::fabs(error) < options_.turnInPlace) {
    const double turnFactor = 1.0 - std::fabs(error) / options_.turnInPlace;
    const double approach = std::min(1.0, length(p, goal) / 0.4);  // slow down over the last 0.4 m
    cmd.v = options_.maxLinear * turnFactor * std::max(approach, 0.25);
  }
  return cmd;
}

}  // namespace explorb::sim
