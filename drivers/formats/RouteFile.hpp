#pragma once
// The mission's waypoints from a file: an aws_robomaker route_manager routes/route.yaml
// (poses[].pose.position.{x,y}) or a text file of "x y" lines ('#' starts a comment). The simulator's
// scripted drives read routes through this too (sim_bridge/simulator/app/Waypoints). Start-up only: reads a
// file, allocates.
#include <string>
#include <variant>
#include <vector>

namespace explorb::formats {

struct Waypoint {
  double x{0}, y{0};  // m, map frame
};

// The waypoints in map-frame metres, or an error naming the file (and, for text files, the line)
// and what was expected. ".yaml"/".yml" selects the YAML format. An empty route is an error.
[[nodiscard]] std::variant<std::vector<Waypoint>, std::string> loadRoute(const std::string& path);

}  // namespace explorb::formats
