#pragma once
// explorb-bench-dopt's third section: graph_extraction's budget (100 ms at 2 Hz) on a synthetic map
// like a live run's (~600 keyframes, ~60k points): the full rebuild (graph::extractPoseGraph) next
// to graph::IncrementalExtractor after a local BA (the last 20 keyframes and their points moved)
// and after a global BA (everything moved: its full-rebuild fallback), and both with the rebuild
// sliced as graph_extraction runs it (20,000 points a run).

#include <chrono>

namespace explorb::bench {

// Milliseconds from a to b, the unit every row of explorb-bench-dopt prints.
inline double ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Prints the rows; false when incremental and full disagree (relative 1e-9 on information and weights).
bool extractionRows(int keyframes, int pointsPerKeyframe);

}  // namespace explorb::bench
