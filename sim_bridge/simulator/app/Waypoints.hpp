#pragma once
// Waypoints for scripted drives: from a world's routes/route.yaml (aws_robomaker route_manager
// format: poses[].pose.position.{x,y}), from a text file of "x y" lines ('#' starts a comment),
// or a figure-eight around the start sized to the free space there.
#include <string>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/motion/PathPlanner.hpp"
#include "sim_bridge/simulator/world/BasePose.hpp"
#include "sim_bridge/simulator/world/FreeSpace.hpp"

namespace explorb::sim {

// The error names the file and, for text files, the line.
std::variant<std::vector<Point2>, std::string> loadWaypoints(const std::string& path);

// A scripted drive's route: the waypoints of `path` (or, when empty, a figure-eight around the start)
// joined by planned collision-free legs into one polyline from the start; unreachable waypoints are
// reported on stdout and skipped. The error says why there is no route.
std::variant<std::vector<Point2>, std::string> scriptedRoute(const std::string& path, const BasePose& start,
                                                             const PathPlanner& planner);
double routeLength(const std::vector<Point2>& route);

// The scripted drives' planner: the world's collision geometry cut at the base's heights, 5 cm cells.
PathPlanner scriptPlanner(const World& world, double footprintRadius);

// Two loops, left then right, through the start, along its heading: the largest of a few sizes
// whose every waypoint keeps a safe clearance; empty when not even the smallest fits.
std::vector<Point2> figureEight(const BasePose& start, const PathPlanner& planner);

}  // namespace explorb::sim
