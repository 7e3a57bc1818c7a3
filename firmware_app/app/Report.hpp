#pragma once
// Human-readable start-up and timing reports, and the self-check's verdict.
#include <ostream>
#include <string>
#include <vector>

#include "firmware_app/topology/Deployment.hpp"

namespace explorb::app {

struct Check {
  std::string what;
  bool ok;
};

void printStartup(std::ostream& os, const Deployment& d);
void printTiming(std::ostream& os, const rt::Scheduler& s);
// The SLAM's counters: frames tracked and lost, keyframes, map points, camera frames dropped.
void printSlam(std::ostream& os, const Deployment& d);
// One line while running: mission clock, distance, waypoint, keyframes, loops, tracking state and
// the tasks over budget so far.
void printProgress(std::ostream& os, const Deployment& d, double wallS);
// The self-check's functional checks after a run of `durationS` seconds (workers stopped).
std::vector<Check> selfChecks(const Deployment& d, double durationS);
// What the self-check warns of without failing: DDS on a network other than loopback (SPEC section
// 8: a CYCLONEDDS_URI or deployment XML can open it to the robot's network), or not known.
std::vector<std::string> selfWarnings(const Deployment& d);

}  // namespace explorb::app
