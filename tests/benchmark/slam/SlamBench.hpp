#pragma once
// explorb-bench-slam's shared pieces: the loaded sequence, percentiles, the table's row printer.
#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "firmware_app/slam/map/Map.hpp"
#include "tests/support/Percentiles.hpp"

namespace explorb::bench {

// Every frame of a TUM folder decoded up front (grey 8-bit, depth 16-bit), so no file I/O is timed.
struct Sequence {
  std::string dir;
  std::vector<cv::Mat> gray, depth;
  std::vector<double> stamps;
  slam::RgbdCamera cam;
  double depthFactor{5000};
};

using Stats = test::Percentiles;
inline Stats stats(std::vector<double> v) { return test::percentiles(std::move(v)); }

// "  name   p50 p99 max   goal   verdict" (verdict: "ok", "MISSED" or "").
void row(const char* name, const Stats& s, const char* goal, const char* verdict);
void note(const std::string& text);  // an indented line of explanation

// How the map is shaped: what the synthetic growth copies from the tracked map.
struct MapShape {
  int keyframes{0}, points{0};
  double pointsPerKeyframe{0}, observationsPerPoint{0}, covisiblePerKeyframe{0};
};
MapShape shapeOf(const slam::Map& map);

// Memory after `keyframes` keyframes (section 4 of the program), printed.
void memoryRows(const Sequence& seq, const MapShape& tracked, int keyframes);

}  // namespace explorb::bench
