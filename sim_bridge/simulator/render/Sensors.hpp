#pragma once
// The emulated sensors (SPEC section 6): a Kinect v1 RGB-D camera and a 2D lidar, ray cast in a
// RayScene. Noise is drawn from a caller-owned generator, so a run is deterministic for a seed;
// set the noise parameters to zero for exact geometry in tests.
#include <opencv2/core.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "sim_bridge/simulator/render/RayScene.hpp"
#include "sim_bridge/simulator/world/BasePose.hpp"

namespace explorb::sim {

struct CameraModel {
  int width{640}, height{480};
  double fx{525}, fy{525}, cx{319.5}, cy{239.5};
  double mountForward{0.20}, mountHeight{0.21};  // m from the base centre, looking level along the heading
  double minDepth{0.5}, maxDepth{4.5};           // m; outside: depth 0 (invalid)
  // Depth noise sigma(d) = a + b (d - 0.4)^2 m (the Kinect v1 model of Nguyen et al. 2012), then
  // quantised to 1 mm. Zero both for exact depth.
  double noiseA{0.0012}, noiseB{0.0019};
  // A pixel whose depth differs from a 4-neighbour's by more than this fraction is invalid (the
  // Kinect's shadow at depth discontinuities); 0 disables it.
  double discontinuity{0.05};
  double ambient{0.35};  // shading: albedo * (ambient + (1 - ambient) |n . view|)

  static CameraModel kinect() { return {}; }
  // The paper's Gazebo camera: 720x720, 90 degree horizontal field of view.
  static CameraModel paper720() {
    CameraModel c;
    c.width = c.height = 720;
    c.fx = c.fy = 360;
    c.cx = c.cy = 359.5;
    return c;
  }
};

struct RgbdImage {
  cv::Mat color;  // CV_8UC3 RGB
  cv::Mat depth;  // CV_16UC1 millimetres, 0 = invalid
};

// Renders what the camera on a base at `pose` sees.
void renderRgbd(const RayScene& scene, const World& world, const CameraModel& cam, const BasePose& pose,
                std::mt19937_64& rng, RgbdImage& out);

struct LidarModel {
  int beams{720};
  double minRange{0.10}, maxRange{15.0};  // m
  double height{0.13};                    // m above the floor, at the base centre
  double sigma{0.01};                     // m, Gaussian range noise
};

// Ranges (m) counter-clockwise from -pi, REP 117: +inf where nothing is within maxRange.
void castScan(const RayScene& scene, const LidarModel& lidar, const BasePose& pose, std::mt19937_64& rng,
              std::vector<float>& ranges);

}  // namespace explorb::sim
