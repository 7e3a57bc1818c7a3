#pragma once
// The robot's part of a run folder (SPEC section 7), written by the main thread after the workers
// stopped: trajectory.tum (base_link in map for every tracked frame, each relative to its
// keyframe as the map finally has it, so loop corrections show), pose_graph.g2o (the weighted
// pose graph of the final map), timing.json (every task against its budget) and robot.json (why
// the run ended, the SLAM's and the mission's counters, times). Every file is written as
// NAME.part and renamed when complete. The simulator writes ground_truth.tum and sim.json beside
// them; explorb-report turns the folder into metrics.json and map.png.
#include <string>
#include <variant>
#include <vector>

#include "firmware_app/topology/Deployment.hpp"

namespace explorb::app {

struct RunSummary {
  std::string endReason;  // route_done, tracking_lost, simulator_lost, stopped (signal), duration
  double wallTimeS{0}, simTimeS{0};
};

// The files written, or the first error (naming the file).
std::variant<std::vector<std::string>, std::string> writeRunFolder(const std::string& dir, Deployment& d,
                                                                   const RunSummary& summary);

}  // namespace explorb::app
