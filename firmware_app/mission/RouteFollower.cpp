#include "firmware_app/mission/RouteFollower.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace explorb::mission {
namespace {

double distance(Point a, Point b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace

const char* toString(EventKind k) noexcept {
  switch (k) {
    case EventKind::Reached:
      return "reached";
    case EventKind::Skipped:
      return "skipped";
    case EventKind::Nudged:
      return "nudged";
    case EventKind::Done:
      return "done";
  }
  return "?";
}

const char* toString(SkipReason r) noexcept {
  switch (r) {
    case SkipReason::None:
      return "none";
    case SkipReason::Timeout:
      return "timeout";
    case SkipReason::NoPath:
      return "no path";
    case SkipReason::Occupied:
      return "occupied";
    case SkipReason::OutOfGrid:
      return "out of grid";
  }
  return "?";
}

RouteFollower::RouteFollower(std::vector<Point> route, const RouteFollowerOptions& options)
    : route_(std::move(route)),
      options_(options),
      grid_(options.grid),
      cameraGrid_(options.cameraGrid),
      planner_(grid_, options.planner, &cameraGrid_),
      tracker_(options.tracker) {
  assert(!route_.empty());
  if (route_.empty()) state_ = State::Done;
}

double RouteFollower::distanceToWaypoint() const noexcept {
  if (state_ == State::Done) return 0.0;
  if (!havePose_) return std::numeric_limits<double>::infinity();
  return distance({pose_.x, pose_.y}, target_);
}

void RouteFollower::push(const Event& e) noexcept {
  if (eventCount_ == kEventCapacity) {  // the caller is not polling: keep the newest
    eventHead_ = (eventHead_ + 1) % kEventCapacity;
    --eventCount_;
    ++counters_.eventsDropped;
  }
  events_[static_cast<std::size_t>((eventHead_ + eventCount_) % kEventCapacity)] = e;
  ++eventCount_;
}

bool RouteFollower::nextEvent(Event& out) noexcept {
  if (eventCount_ == 0) return false;
  out = events_[static_cast<std::size_t>(eventHead_)];
  eventHead_ = (eventHead_ + 1) % kEventCapacity;
  --eventCount_;
  return true;
}

void RouteFollower::activate(double t) {
  active_ = true;
  planned_ = false;
  nudged_ = false;
  noPath_ = 0;
  activatedAt_ = t;
  target_ = route_[static_cast<std::size_t>(current_)];
}

void RouteFollower::finishWaypoint(double t, EventKind kind, SkipReason reason) {
  push({t, kind, reason, current_, route_[static_cast<std::size_t>(current_)]});
  if (kind == EventKind::Reached)
    ++counters_.reached;
  else
    ++counters_.skipped;
  ++current_;
  active_ = false;
  tracker_.clearPath();
  if (current_ >= static_cast<int>(route_.size())) {
    state_ = State::Done;
    tracker_.stop();
    push({t, EventKind::Done, SkipReason::None, current_, {}});
  }
}

bool RouteFollower::replanDue(double t) const noexcept {
  if (!planned_) return true;  // a new waypoint
  const double since = t - lastPlanAt_;
  if (since >= options_.replanPeriod) return true;  // also the retry after NoPath
  return tracker_.hasPath() && (tracker_.blocked() || tracker_.done()) && since >= options_.minReplanInterval;
}

void RouteFollower::replan(double t, const Pose2& pose) {
  planned_ = true;
  lastPlanAt_ = t;
  ++counters_.replans;
  planner_.refresh();
  const Point waypoint = route_[static_cast<std::size_t>(current_)];
  if (!planner_.inGrid(waypoint)) {
    finishWaypoint(t, EventKind::Skipped, SkipReason::OutOfGrid);
    return;
  }
  // Nudged again from the waypoint itself at every plan, as the grid learns more about it.
  Point goal = waypoint;
  if (!planner_.safe(waypoint)) {
    if (!planner_.nearestSafe(waypoint, options_.nudgeRadius, goal)) {
      finishWaypoint(t, EventKind::Skipped, SkipReason::Occupied);
      return;
    }
    if (!nudged_ || distance(goal, target_) > planner_.resolution()) {
      push({t, EventKind::Nudged, SkipReason::None, current_, goal});
      ++counters_.nudged;
    }
    nudged_ = true;
  } else {
    nudged_ = false;
  }
  target_ = goal;
  lastPlan_ = planner_.plan({pose.x, pose.y}, goal, path_);
  if (lastPlan_ == PlanStatus::Ok) {
    tracker_.setPath(path_);
    return;
  }
  // NoPath, or the robot itself outside the grid: hold still and retry after replanPeriod.
  tracker_.clearPath();
  ++counters_.noPath;
  if (++noPath_ >= options_.maxNoPath) finishWaypoint(t, EventKind::Skipped, SkipReason::NoPath);
}

Velocity RouteFollower::update(double t_s, const Pose2& pose, const Scan* scanOrNull) {
  return update(t_s, &pose, scanOrNull);
}

Velocity RouteFollower::update(double t_s, const Pose2* poseOrNull, const Scan* scanOrNull) {
  const double dt = started_ ? std::clamp(t_s - lastT_, 0.0, options_.maxDt) : 0.0;
  started_ = true;
  lastT_ = t_s;
  if (state_ == State::Done) return {};
  if (poseOrNull == nullptr || scanOrNull == nullptr || !std::isfinite(poseOrNull->x) ||
      !std::isfinite(poseOrNull->y) || !std::isfinite(poseOrNull->yaw)) {
    tracker_.stop();  // we command zero: the next command ramps up from rest
    return {};
  }
  const Pose2& pose = *poseOrNull;
  pose_ = pose;
  havePose_ = true;
  grid_.integrate(pose, *scanOrNull);

  if (detouring_) {  // back on the route after a detour: a fresh plan and a fresh timeout
    detouring_ = false;
    active_ = false;
    tracker_.clearPath();
  }
  if (!active_) activate(t_s);
  if (distance({pose.x, pose.y}, target_) < options_.tracker.goalTolerance) {
    finishWaypoint(t_s, EventKind::Reached, SkipReason::None);
  } else if (t_s - activatedAt_ > options_.waypointTimeout) {
    finishWaypoint(t_s, EventKind::Skipped, SkipReason::Timeout);
  }
  if (state_ == State::Done) return {};
  if (!active_) activate(t_s);

  if (replanDue(t_s)) replan(t_s, pose);
  if (state_ == State::Done) return {};
  if (!active_) activate(t_s);  // skipped while planning: the next one is planned next cycle

  const Velocity cmd = tracker_.update(pose, scanOrNull, dt);
  if (tracker_.blocked()) counters_.blocked_s += dt;
  return cmd;
}

Velocity RouteFollower::driveTo(double t_s, const Pose2& pose, const Scan& scan, Point goal, bool& arrived) {
  const double dt = started_ ? std::clamp(t_s - lastT_, 0.0, options_.maxDt) : 0.0;
  started_ = true;
  lastT_ = t_s;
  pose_ = pose;
  havePose_ = true;
  grid_.integrate(pose, scan);
  arrived = distance({pose.x, pose.y}, goal) < options_.tracker.goalTolerance;
  if (arrived) {
    tracker_.stop();
    tracker_.clearPath();
    return {};
  }
  const bool newGoal = !detouring_ || distance(goal, detourGoal_) > planner_.resolution();
  if (newGoal || t_s - lastPlanAt_ >= options_.replanPeriod || (tracker_.hasPath() && tracker_.done())) {
    detouring_ = true;
    detourGoal_ = goal;
    lastPlanAt_ = t_s;
    ++counters_.replans;
    planner_.refresh();
    lastPlan_ = planner_.plan({pose.x, pose.y}, goal, path_);
    if (lastPlan_ == PlanStatus::Ok) {
      tracker_.setPath(path_);
    } else {
      tracker_.clearPath();
      ++counters_.noPath;
    }
  }
  if (!tracker_.hasPath()) {
    tracker_.stop();
    return {};
  }
  return tracker_.update(pose, &scan, dt);
}

}  // namespace explorb::mission
