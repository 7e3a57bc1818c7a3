#include "drivers/formats/RouteFile.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace explorb::formats {
namespace {

std::variant<std::vector<Waypoint>, std::string> fromYaml(const std::string& path) {
  if (!std::ifstream(path)) return path + ": cannot open";
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node poses = root["poses"];
    if (!poses || !poses.IsSequence()) return path + ": expected a 'poses' list (route.yaml format)";
    std::vector<Waypoint> out;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const YAML::Node pos = poses[i]["pose"]["position"];
      if (!pos || !pos["x"] || !pos["y"]) return path + ": poses[" + std::to_string(i) + "] has no pose.position.x/y";
      const Waypoint w{pos["x"].as<double>(), pos["y"].as<double>()};
      if (!std::isfinite(w.x) || !std::isfinite(w.y)) {  // YAML reads .nan and .inf as numbers
        return path + ": poses[" + std::to_string(i) + "].pose.position is not finite (expected x, y in metres)";
      }
      out.push_back(w);
    }
    return out;
  } catch (const YAML::Exception& e) {  // unreadable file, bad syntax, a non-number coordinate
    return path + ": " + e.what();
  }
}

std::variant<std::vector<Waypoint>, std::string> fromText(const std::string& path) {
  std::ifstream in(path);
  if (!in) return path + ": cannot open";
  std::vector<Waypoint> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    Waypoint p;
    std::string extra;
    if (!(fields >> p.x)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank or comment only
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

std::variant<std::vector<Waypoint>, std::string> loadRoute(const std::string& path) {
  const bool yaml = path.size() > 5 && (path.ends_with(".yaml") || path.ends_with(".yml"));
  auto result = yaml ? fromYaml(path) : fromText(path);
  if (auto* w = std::get_if<std::vector<Waypoint>>(&result); w != nullptr && w->empty()) return path + ": no waypoints";
  return result;
}

}  // namespace explorb::formats
