#include "sim_bridge/simulator/app/Waypoints.hpp"

#include <cmath>
#include <cstdio>

#include "drivers/formats/RouteFile.hpp"

namespace explorb::sim {

// The route file formats are the robot's mission input (drivers/formats/RouteFile): one reader.
std::variant<std::vector<Point2>, std::string> loadWaypoints(const std::string& path) {
  auto loaded = formats::loadRoute(path);
  if (auto* e = std::get_if<std::string>(&loaded)) return *e;
  std::vector<Point2> out;
  for (const formats::Waypoint& p : std::get<std::vector<formats::Waypoint>>(loaded)) out.push_back({p.x, p.y});
  return out;
}

PathPlanner scriptPlanner(const World& world, double footprintRadius) {
  return PathPlanner(rasteriseCollision(world, {0.05F, 0.15F, 0.25F, 0.35F, 0.45F}, 0.05F),
                     PlannerOptions{footprintRadius});
}

std::vector<Point2> figureEight(const BasePose& start, const PathPlanner& planner) {
  const double c = std::cos(start.yaw), s = std::sin(start.yaw);
  for (const double a : {1.2, 0.9, 0.6}) {  // half the length of the eight, m
    std::vector<Point2> points;
    bool fits = true;
    constexpr int kPoints = 16;
    for (int i = 1; i <= kPoints && fits; ++i) {
      // Lemniscate of Gerono: (a sin t, a sin t cos t), through the origin heading forward-left.
      const double t = 2 * M_PI * i / kPoints;
      const double fx = a * std::sin(t), fy = a * std::sin(t) * std::cos(t);
      const Point2 p{start.x + c * fx - s * fy, start.y + s * fx + c * fy};
      fits = planner.clearance(p) >= 0.35;
      points.push_back(p);
    }
    if (fits) return points;
  }
  return {};
}

std::variant<std::vector<Point2>, std::string> scriptedRoute(const std::string& path, const BasePose& start,
                                                             const PathPlanner& planner) {
  std::vector<Point2> waypoints;
  if (path.empty()) {
    waypoints = figureEight(start, planner);
    if (waypoints.empty()) {
      return "no room for a figure-eight around (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
             "): give --pose elsewhere or --path";
    }
  } else {
    auto loaded = loadWaypoints(path);
    if (auto* e = std::get_if<std::string>(&loaded)) return *e;
    waypoints = std::move(std::get<std::vector<Point2>>(loaded));
  }
  std::vector<Point2> route{{start.x, start.y}};
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    auto leg = planner.plan(route.back(), waypoints[i]);
    if (!leg) {
      std::printf("  waypoint %zu (%.2f, %.2f) is not safely reachable: skipped\n", i + 1, waypoints[i].x,
                  waypoints[i].y);
      continue;
    }
    route.insert(route.end(), leg->begin() + 1, leg->end());
  }
  if (route.size() < 2) {
    return "none of the " + std::to_string(waypoints.size()) + " waypoints is reachable from (" +
           std::to_string(start.x) + ", " + std::to_string(start.y) + ")";
  }
  std::printf("route: %zu waypoints, %zu path points, %.1f m\n", waypoints.size(), route.size(), routeLength(route));
  return route;
}

double routeLength(const std::vector<Point2>& r) {
  double len = 0;
  for (std::size_t i = 1; i < r.size(); ++i) len += std::hypot(r[i].x - r[i - 1].x, r[i].y - r[i - 1].y);
  return len;
}

}  // namespace explorb::sim
