#include "sim_bridge/sim/Waypoints.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace explorb::sim {
namespace {

std::variant<std::vector<Point2>, std::string> fromYaml(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node poses = root["poses"];
    if (!poses || !poses.IsSequence()) return path + ": expected a 'poses' list (route.yaml format)";
    std::vector<Point2> out;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const YAML::Node pos = poses[i]["pose"]["position"];
      if (!pos || !pos["x"] || !pos["y"]) return path + ": poses[" + std::to_string(i) + "] has no pose.position.x/y";
      out.push_back({pos["x"].as<double>(), pos["y"].as<double>()});
    }
    return out;
  } catch (const YAML::Exception& e) {
    return path + ": " + e.what();
  }
}

std::variant<std::vector<Point2>, std::string> fromText(const std::string& path) {
  std::ifstream in(path);
  if (!in) return path + ": cannot open";
  std::vector<Point2> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    Point2 p;
    std::string extra;
    if (!(fields >> p.x)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
      return path + ":" + std::to_string(n) + ": expected \"x y\" (metres), got '" + line + "'";
    }
    if (!(fields >> p.y) || (fields >> extra) || !std::isfinite(p.x) || !std::isfinite(p.y)) {
      return path + ":" + std::to_string(n) + ": expected \"x y\" (metres), got '" + line + "'";
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::variant<std::vector<Point2>, std::string> loadWaypoints(const std::string& path) {
  const bool yaml = path.size() > 5 && (path.ends_with(".yaml") || path.ends_with(".yml"));
  auto result = yaml ? fromYaml(path) : fromText(path);
  if (auto* w = std::get_if<std::vector<Point2>>(&result); w != nullptr && w->empty()) return path + ": no waypoints";
  return result;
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

}  // namespace explorb::sim
