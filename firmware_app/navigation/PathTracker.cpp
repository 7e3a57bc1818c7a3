#include "firmware_app/navigation/PathTracker.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::navigation {
namespace {

double distance(Point a, Point b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace

PathTracker::PathTracker(const TrackerOptions& options) : options_(options) {}

void PathTracker::setPath(const Path& path) {
  size_ = path.size();
  double s = 0;
  for (int i = 0; i < size_; ++i) {
    if (i > 0) s += distance(path[i - 1], path[i]);
    points_[static_cast<std::size_t>(i)] = path[i];
    arc_[static_cast<std::size_t>(i)] = s;
  }
  s_ = 0;
  segment_ = 0;
  done_ = false;
  blocked_ = false;
  turning_ = false;
  target_ = size_ > 0 ? points_[0] : Point{};
}

void PathTracker::clearPath() {
  size_ = 0;
  done_ = false;
  blocked_ = false;
}

void PathTracker::stop() { last_ = {}; }

// The point at arc length `s` (clamped to the path), searching forward from `segment`, which is
// left on the segment holding it.
Point PathTracker::pointAt(double s, int& segment) const noexcept {
  if (size_ == 1) return points_[0];
  s = std::clamp(s, 0.0, length());
  while (segment + 2 < size_ && arc_[static_cast<std::size_t>(segment + 1)] < s) ++segment;
  const auto i = static_cast<std::size_t>(segment);
  const double len = arc_[i + 1] - arc_[i];
  const double t = len > 0 ? (s - arc_[i]) / len : 1.0;
  return {points_[i].x + t * (points_[i + 1].x - points_[i].x), points_[i].y + t * (points_[i + 1].y - points_[i].y)};
}

// Moves s_ to the first local minimum of the distance to `p` ahead of it: a point on the way back
// of a doubled-back path is never taken while the way out still runs closer and then away.
void PathTracker::advanceProgress(Point p) {
  int seg = segment_;
  double best = distance(p, pointAt(s_, seg)), bestS = s_;
  const double end = std::min(length(), s_ + options_.searchWindow);
  for (double s = s_ + options_.searchStep; s < end + options_.searchStep; s += options_.searchStep) {
    const double at = std::min(s, end);
    const double d = distance(p, pointAt(at, seg));
    if (d < best) {
      best = d;
      bestS = at;
    } else if (d > best + options_.searchHysteresis) {
      break;
    }
  }
  s_ = bestS;
  while (segment_ + 2 < size_ && arc_[static_cast<std::size_t>(segment_ + 1)] < s_) ++segment_;
}

// The arc length of the look-ahead point: `lookahead` past the progress point, or the nearer point
// where the distance from the robot stops growing and falls again by more than the hysteresis (the
// path turns back: `cusp`). Looks a little past the look-ahead so a cusp there is seen in time.
double PathTracker::lookaheadS(Point p, bool& cusp) const noexcept {
  cusp = false;
  int seg = segment_;
  double farthest = distance(p, pointAt(s_, seg)), farthestS = s_;
  const double ahead = std::min(length(), s_ + options_.lookahead);
  const double end = std::min(length(), ahead + 2 * options_.searchHysteresis);
  for (double s = s_ + options_.searchStep; s < end + options_.searchStep; s += options_.searchStep) {
    const double at = std::min(s, end);
    const double d = distance(p, pointAt(at, seg));
    if (d > farthest) {
      farthest = d;
      farthestS = at;
    } else if (d < farthest - options_.searchHysteresis && farthestS < ahead) {
      cusp = true;
      return farthestS;
    }
  }
  return ahead;
}

bool PathTracker::obstacleAhead(const Scan& scan, double v) const noexcept {
  if (scan.ranges == nullptr) return false;
  const double reach = options_.footprintRadius + options_.stopDistance + v * v / (2.0 * options_.maxLinearAccel);
  for (int i = 0; i < scan.count; ++i) {
    const double a = std::remainder(scan.angleMin + i * scan.angleIncrement, 2 * M_PI);
    if (std::fabs(a) > options_.safetySector) continue;
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.rangeMin || r >= scan.rangeMax) continue;  // no return
    if (r < reach) return true;
  }
  return false;
}

Velocity PathTracker::ramp(Velocity want, double dt) const noexcept {
  const double dv = options_.maxLinearAccel * dt, dw = options_.maxAngularAccel * dt;
  return {std::clamp(want.v, last_.v - dv, last_.v + dv), std::clamp(want.w, last_.w - dw, last_.w + dw)};
}

Velocity PathTracker::update(const Pose2& pose, const Scan* scan, double dt_s) {
  blocked_ = false;
  if (size_ == 0 || done_) {
    last_ = {};
    return last_;
  }
  const Point p{pose.x, pose.y};
  advanceProgress(p);
  const Point end = points_[static_cast<std::size_t>(size_ - 1)];
  if (remaining() <= 2 * options_.goalTolerance && distance(p, end) < options_.goalTolerance) {
    done_ = true;
    last_ = {};
    return last_;
  }
  bool cusp = false;
  double targetS = lookaheadS(p, cusp);
  int seg = segment_;
  if (cusp && distance(p, pointAt(targetS, seg)) < options_.cuspTolerance) {  // at the turning point: past it
    s_ = targetS;
    while (segment_ + 2 < size_ && arc_[static_cast<std::size_t>(segment_ + 1)] < s_) ++segment_;
    targetS = lookaheadS(p, cusp);
  }
  seg = segment_;
  target_ = pointAt(targetS, seg);
  // Slow down for the end of the path, and for a cusp, where the robot turns round.
  const double toStop = cusp ? std::min(remaining(), distance(p, target_)) : remaining();
  // The look-ahead point in the robot frame.
  const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
  const double dx = target_.x - p.x, dy = target_.y - p.y;
  const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
  const double error = std::atan2(ly, lx);
  if (std::fabs(error) > options_.turnInPlace)
    turning_ = true;
  else if (std::fabs(error) < options_.turnInPlaceExit)
    turning_ = false;

  Velocity want;
  if (turning_) {
    want.w = std::clamp(options_.headingGain * error, -options_.maxAngular, options_.maxAngular);
  } else {
    const double approach = std::clamp(toStop / options_.slowdown, options_.minApproach, 1.0);
    want.v = options_.maxLinear * approach;
    const double d2 = lx * lx + ly * ly;
    want.w = d2 > 1e-9 ? want.v * 2.0 * ly / d2 : 0.0;  // pure pursuit: curvature 2 y / L^2
    if (std::fabs(want.w) > options_.maxAngular) {      // keep the curvature, slow down
      want.v *= options_.maxAngular / std::fabs(want.w);
      want.w = std::copysign(options_.maxAngular, want.w);
    }
  }
  Velocity cmd = ramp(want, dt_s);
  cmd.v = std::max(0.0, cmd.v);  // never backwards: the lidar-checked sector is ahead
  if (cmd.v > 0 && scan != nullptr && obstacleAhead(*scan, cmd.v)) {
    cmd.v = 0;
    blocked_ = true;
  }
  last_ = cmd;
  return cmd;
}

}  // namespace explorb::navigation
