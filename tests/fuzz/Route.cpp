// Fuzzes the route file loader (drivers/formats/RouteFile) on one of its forms, by the file name's
// extension EXPLORB_ROUTE_EXT: ".txt" ("x y" lines, '#' comments; seeds: the SLAM tests' house
// loops) or ".yaml" (route_manager's route.yaml; seed: a route.yaml of the unit tests' form). Any
// file gives waypoints, all finite, or an error naming the file.
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "drivers/formats/RouteFile.hpp"
#include "tests/fuzz/FuzzSupport.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (explorb::fuzz::Scratch::dir() / ("route" EXPLORB_ROUTE_EXT)).string();
  explorb::fuzz::writeFile(path, explorb::fuzz::bytesOf(data, size));
  const auto r = explorb::formats::loadRoute(path);
  if (const auto* w = std::get_if<std::vector<explorb::formats::Waypoint>>(&r)) {
    if (w->empty()) __builtin_trap();
    for (const auto& p : *w) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) __builtin_trap();  // a waypoint the robot cannot drive to
    }
  } else if (std::get<std::string>(r).rfind(path, 0) != 0) {
    __builtin_trap();  // the error must name the file
  }
  return 0;
}
