#pragma once
// map.png, like the paper's figures: the world's reference 2D map as background, the ground truth
// (thin green), the estimate (blue), the pose graph (edges coloured by weight on a log scale,
// keyframe camera positions as dots), the start, a legend and a scale bar; cropped to what the
// trajectories and the graph cover plus kMarginM, at least kMinWidthPx wide.
//
// Backgrounds: the AWS worlds' ROS map_server maps (maps/turtlebot3_waffle_pi/map.yaml + map.pgm,
// trinary mode), or, for the procedural world or a world without one, its collision geometry cut
// at the robot's heights (sim::rasteriseCollision), free space reachable from the start in white.
#include <opencv2/core.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <variant>

#include "sim_bridge/ground/report/Metrics.hpp"
#include "sim_bridge/ground/report/RunFolder.hpp"
#include "sim_bridge/simulator/world/World.hpp"

namespace explorb::report {

constexpr double kMarginM = 1.0;
constexpr int kMinWidthPx = 800;

struct Background {
  cv::Mat image;                  // CV_8UC3 BGR; row 0 is the largest y (north up)
  double resolution{0.05};        // m per pixel
  double originX{0}, originY{0};  // world position of the bottom-left pixel's outer corner, m
  std::string description;        // for metrics.json: where it came from
};

// A map_server map: the YAML's image (relative to the YAML's folder), resolution, origin (yaw must
// be 0), negate, occupied_thresh and free_thresh. The error names the file and what was expected.
[[nodiscard]] std::variant<Background, std::string> loadMapServerMap(const std::string& yamlPath);

// The world's collision geometry at the base's heights, 0.05 m cells; free cells reachable from
// (startX, startY) white, other free cells light grey.
[[nodiscard]] Background rasterisedBackground(const sim::World& world, double startX, double startY);

// Where the run started: the first ground-truth position, else the first estimated one.
[[nodiscard]] std::optional<Eigen::Vector2d> startPosition(const RunFolder& run);

// The region of the trajectories and the pose graph (the whole background when there is none).
[[nodiscard]] cv::Mat drawMap(const Background& background, const RunFolder& run, const TrajectoryErrors& errors);

}  // namespace explorb::report
