#pragma once
// The robot's temporary mission: drive through a list of waypoints on nothing but its own pose
// estimate, 2-D lidar and depth camera. Each update adds the scan to a LidarGrid (there is no map;
// the camera's obstacles have a grid of their own, addObstacles), replans to the current waypoint
// with the GridPlanner every replanPeriod, or sooner when the tracker is blocked or has run out of
// path, and tracks the path with the PathTracker.
//
// A waypoint is reached within the tracker's goalTolerance. One whose cell turns out occupied is
// nudged to the nearest safe cell within nudgeRadius, or skipped; one not reached within
// waypointTimeout, or for which the planner finds no path maxNoPath times, is skipped. What happened
// is counted and queued as events (a small fixed ring the caller polls). Without a pose or a scan
// the command is zero; deciding whether that is a fault is the caller's business.
//
// All memory is allocated at construction; update() never allocates.
#include <array>
#include <cstdint>
#include <vector>

#include "firmware_app/navigation/GoalDriver.hpp"
#include "firmware_app/navigation/GridPlanner.hpp"
#include "firmware_app/mapping/LidarGrid.hpp"
#include "firmware_app/navigation/Path.hpp"
#include "firmware_app/navigation/PathTracker.hpp"
#include "firmware_app/mapping/Types.hpp"

namespace explorb::mission {

using mapping::GridOptions;
using mapping::LidarGrid;
using mapping::Point;
using mapping::Pose2;
using mapping::Scan;
using mapping::Velocity;
using navigation::GridPlanner;
using navigation::Path;
using navigation::PathTracker;
using navigation::PlannerOptions;
using navigation::PlanStatus;
using navigation::TrackerOptions;

struct RouteFollowerOptions {
  GridOptions grid{};
  // The depth camera's obstacles (addObstacles): it sees nothing nearer than 0.7 m of the base
  // centre (0.5 m minimum depth, mounted 0.2 m ahead).
  GridOptions cameraGrid{.blindRadius = 0.75};
  PlannerOptions planner{};
  TrackerOptions tracker{};
  double replanPeriod{1.0};        // s
  double minReplanInterval{0.25};  // s between plans asked for by a blocked tracker or an exhausted path
  double waypointTimeout{60.0};    // s from a waypoint becoming current to giving it up
  int maxNoPath{3};                // NoPath answers for one waypoint before giving it up
  double nudgeRadius{0.5};         // m an occupied waypoint may be moved to a safe cell
  double maxDt{0.5};               // s; a longer gap between updates ramps as if it were this
};

enum class EventKind : std::uint8_t { Reached, Skipped, Nudged, Done };
enum class SkipReason : std::uint8_t { None, Timeout, NoPath, Occupied, OutOfGrid };
[[nodiscard]] const char* toString(EventKind k) noexcept;
[[nodiscard]] const char* toString(SkipReason r) noexcept;

struct Event {
  double t_s{0};
  EventKind kind{EventKind::Reached};
  SkipReason reason{SkipReason::None};  // for Skipped
  int waypoint{-1};                     // route index
  Point where{};                        // the waypoint (Nudged: where it was moved to)
};

struct RouteCounters {
  int reached{0}, skipped{0}, nudged{0};
  int replans{0}, noPath{0};
  double blocked_s{0};   // time the tracker held forward motion for an obstacle
  int eventsDropped{0};  // events overwritten before the caller polled them
};

class RouteFollower final : public navigation::GoalDriver {
 public:
  enum class State : std::uint8_t { Following, Done };
  static constexpr int kEventCapacity = 32;

  // `route` must not be empty (loadRoute() never returns an empty one).
  explicit RouteFollower(std::vector<Point> route, const RouteFollowerOptions& options = {});

  // One control cycle at time t_s (any monotonic clock, s) with the current pose of base_link in the
  // map and the latest scan (nullptr: none). Returns the velocity command; zero when Done or when
  // the pose or the scan is missing.
  [[nodiscard]] Velocity update(double t_s, const Pose2& pose, const Scan* scanOrNull);
  [[nodiscard]] Velocity update(double t_s, const Pose2* poseOrNull, const Scan* scanOrNull);
  // A detour (the recovery when tracking is lost): drives to `goal` on the same grid, planner and
  // tracker instead of the current waypoint, which is neither reached nor skipped meanwhile (its
  // timeout starts again when update() resumes the route). `arrived`: within the goal tolerance
  // (the command is then zero); a goal without a path gives zero too (`arrived` false).
  [[nodiscard]] Velocity driveTo(double t_s, const Pose2& pose, const Scan& scan, Point goal, bool& arrived) override;

  // Obstacles the depth camera saw from `pose` (a virtual scan, mapping/DepthScan): they go into a grid
  // of their own that the planner reads beside the lidar's, so the lidar's beams passing over a
  // sill or under a shelf never clear what the camera saw there.
  void addObstacles(const Pose2& pose, const Scan& scan) { cameraGrid_.integrate(pose, scan); }

  // The oldest event not yet polled; false when there is none.
  [[nodiscard]] bool nextEvent(Event& out) noexcept;

  [[nodiscard]] State state() const noexcept { return state_; }
  [[nodiscard]] int currentWaypoint() const noexcept { return current_; }  // == waypointCount() when Done
  [[nodiscard]] int waypointCount() const noexcept { return static_cast<int>(route_.size()); }
  [[nodiscard]] int reached() const noexcept { return counters_.reached; }
  [[nodiscard]] int skipped() const noexcept { return counters_.skipped; }
  [[nodiscard]] Point target() const noexcept { return target_; }  // the current waypoint, nudged
  [[nodiscard]] double distanceToWaypoint() const noexcept;        // from the last pose, m
  [[nodiscard]] const RouteCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const std::vector<Point>& route() const noexcept { return route_; }
  [[nodiscard]] const LidarGrid& grid() const noexcept { return grid_; }
  [[nodiscard]] const LidarGrid& cameraGrid() const noexcept { return cameraGrid_; }
  [[nodiscard]] const Path& path() const noexcept { return path_; }
  [[nodiscard]] const PathTracker& tracker() const noexcept { return tracker_; }
  [[nodiscard]] PlanStatus lastPlan() const noexcept { return lastPlan_; }

 private:
  void activate(double t);
  void finishWaypoint(double t, EventKind kind, SkipReason reason);
  void push(const Event& e) noexcept;
  [[nodiscard]] bool replanDue(double t) const noexcept;
  void replan(double t, const Pose2& pose);

  std::vector<Point> route_;
  RouteFollowerOptions options_;
  LidarGrid grid_;
  LidarGrid cameraGrid_;
  GridPlanner planner_;
  PathTracker tracker_;
  Path path_;

  State state_{State::Following};
  int current_{0};
  bool active_{false};     // current_ has been set up (start time, target)
  bool planned_{false};    // a plan was tried for current_
  bool detouring_{false};  // the last command was a detour's: the route replans when it resumes
  Point detourGoal_{};
  bool nudged_{false};
  Point target_{};
  double activatedAt_{0};
  double lastPlanAt_{0};
  int noPath_{0};  // for current_
  PlanStatus lastPlan_{PlanStatus::Ok};
  bool started_{false};
  double lastT_{0};
  Pose2 pose_{};
  bool havePose_{false};
  RouteCounters counters_{};

  std::array<Event, kEventCapacity> events_{};
  int eventHead_{0}, eventCount_{0};
};

}  // namespace explorb::mission
