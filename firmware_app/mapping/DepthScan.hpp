#pragma once
// A virtual scan from the RGB-D camera's depth image, for what the 2-D lidar cannot see: the lidar
// looks along one plane (0.13 m above the floor), so a window's sill below it, or a shelf's
// overhang or a table top above it at the base's height, is not in its scan
// (pointcloud_to_laserscan's idea, on the image). Every sampled pixel with depth becomes a point
// in base_link; a point between minHeight and maxHeight and within rangeMax is an obstacle, and
// each beam (an angle about the base centre) keeps its nearest. A beam with no obstacle carries no reading at all
// (range 0, below rangeMin): a pixel without depth is too near or too far to be measured, so silence clears nothing and
// an obstacle the robot came too close to see stays in the grid. Plain function, no allocation.
#include <array>
#include <cstdint>

#include "firmware_app/mapping/Types.hpp"

namespace explorb::mapping {

// A pinhole depth camera mounted level on the base, looking along its heading.
struct DepthCamera {
  double fx{525}, fy{525}, cx{319.5}, cy{239.5};  // pixels
  double forward{0.20}, height{0.21};             // m, optical centre ahead of and above the base centre
};

struct DepthScanOptions {
  double minHeight{0.08};  // m above the floor: lower points are the floor (and its depth noise)
  double maxHeight{0.50};  // m: the base and what it carries (the simulator's footprint reaches 0.45)
  double rangeMax{3.0};    // m from the base centre: farther depth is too noisy to mark
  int step{4};             // pixels between samples, in both directions
};

struct DepthScan {
  static constexpr int kBeams = 128;
  static constexpr double kAngleMin = -0.64, kAngleIncrement = 0.01;  // rad; covers the Kinect's 62.7 degrees
  std::array<float, kBeams> ranges{};                                 // m from the base centre; 0: no obstacle seen

  // The scan for LidarGrid::integrate (a view: this object must outlive its use).
  [[nodiscard]] Scan view() const noexcept { return {kAngleMin, kAngleIncrement, 0.01, 1e9, ranges.data(), kBeams}; }
};

// `depth`: row-major millimetres, 0 invalid. Returns the number of beams with an obstacle.
int depthScan(const std::uint16_t* depth, int width, int height, const DepthCamera& camera,
              const DepthScanOptions& options, DepthScan& out) noexcept;

}  // namespace explorb::mapping
