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

// The run folder while the workers run, so that a killed or crashed run keeps what it had (SPEC
// section 8): every `periodS` trajectory.tum (each tracked frame's pose as tracked then; loop
// corrections come only with the final file), timing.json and robot.json (the counters any thread
// may read, "checkpoint": true), each written atomically. On the main thread, off the real-time
// path; writeRunFolder at the end replaces all three.
class Checkpoints {
 public:
  Checkpoints(std::string dir, double periodS);  // dir empty: no run folder, nothing written
  // Every 100 ms or so: takes tracking's new poses, and writes once a period has passed. The first
  // error (naming the file), else empty.
  std::string poll(Deployment& d, const RunSummary& sofar);
  [[nodiscard]] int written() const noexcept { return written_; }

 private:
  std::string dir_;
  rt::Nanos period_, next_;
  std::vector<std::pair<double, slam::SE3>> live_;
  int written_{0};
};

}  // namespace explorb::app
