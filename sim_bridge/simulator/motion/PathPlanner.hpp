#pragma once
// Collision-free paths for scripted drives: A* over the world's free-space grid (8-connected),
// cells closer to the collision geometry than the footprint radius forbidden and cells within
// `comfort` of it penalised, so that paths keep to the middle of corridors and doorways; the cell
// path is then shortened to the waypoints a straight drive can join without leaving the safe set.
#include <optional>
#include <vector>

#include "sim_bridge/simulator/world/FreeSpace.hpp"

namespace explorb::sim {

struct Point2 {
  double x{0}, y{0};
};

struct PlannerOptions {
  double footprintRadius{0.15};  // m; the robot's circle
  double margin{0.05};           // m added to the radius for the hard limit
  double comfort{0.45};          // m of clearance below which a cell costs extra
  double comfortWeight{4.0};     // extra cost per cell at zero comfort clearance
};

class PathPlanner {
 public:
  PathPlanner(FreeSpaceGrid grid, const PlannerOptions& options = {});

  // From `start` to `goal`, both included; nullopt when the goal is not safely reachable.
  [[nodiscard]] std::optional<std::vector<Point2>> plan(Point2 start, Point2 goal) const;
  // Distance from (x, y) to the nearest occupied cell, m (0 outside the grid).
  [[nodiscard]] double clearance(Point2 p) const;
  [[nodiscard]] bool safe(Point2 p) const { return clearance(p) >= hardLimit_; }

 private:
  [[nodiscard]] bool lineSafe(int from, int to, double need) const;
  [[nodiscard]] Point2 centre(int cell) const;

  FreeSpaceGrid grid_;
  PlannerOptions options_;
  double hardLimit_;
  double resolution_;              // m per cell
  std::vector<double> clearance_;  // per cell, m
};

}  // namespace explorb::sim
