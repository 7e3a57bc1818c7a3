#include "firmware_app/mapping/DepthScan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace explorb::mapping {

int depthScan(const std::uint16_t* depth, int width, int height, const DepthCamera& camera,
              const DepthScanOptions& options, DepthScan& out) noexcept {
  constexpr float kNone = std::numeric_limits<float>::infinity();
  out.ranges.fill(kNone);
  const int step = std::max(1, options.step);
  for (int v = step / 2; v < height; v += step) {
    const std::uint16_t* row = depth + static_cast<std::ptrdiff_t>(v) * width;
    const double down = (v - camera.cy) / camera.fy;  // optical y per metre of depth
    for (int u = step / 2; u < width; u += step) {
      if (row[u] == 0) continue;
      const double z = 1e-3 * row[u];  // optical z: forward
      const double h = camera.height - down * z;
      if (h < options.minHeight || h > options.maxHeight) continue;
      const double x = camera.forward + z, y = -(u - camera.cx) / camera.fx * z;  // base_link
      const double r = std::hypot(x, y);
      if (r > options.rangeMax) continue;
      const long beam = std::lround((std::atan2(y, x) - DepthScan::kAngleMin) / DepthScan::kAngleIncrement);
      if (beam < 0 || beam >= DepthScan::kBeams) continue;
      float& best = out.ranges[static_cast<std::size_t>(beam)];
      best = std::min(best, static_cast<float>(r));
    }
  }
  int seen = 0;
  for (float& r : out.ranges) {
    if (r == kNone)
      r = 0.0F;
    else
      ++seen;
  }
  return seen;
}

}  // namespace explorb::mapping
