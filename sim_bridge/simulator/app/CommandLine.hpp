#pragma once
// explorb-sim's command line: one command (render, run, drive, route) and the options it takes. Each
// command accepts only its own options; a bad or misplaced one is a usage error (exit 2) that
// names it and the expected form.
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/app/Simulation.hpp"
#include "sim_bridge/simulator/app/WorldSetup.hpp"

namespace explorb::sim {

enum class SimCommand { Render, Run, Drive, Route };

struct SimOptions {
  SimCommand command{SimCommand::Render};
  WorldChoice world;
  SimSettings sim;  // camera, lidar, rates, start pose (--pose for render), seed
  std::string out;  // render, drive: output folder
  // run
  std::uint32_t domain{0};
  double realTimeFactor{1.0};  // sim seconds per wall second; 0 = as fast as possible
  double durationS{0};         // sim seconds; 0 = until Ctrl-C (run) / end of path (drive)
  double cmdTimeoutS{0.5};     // sim seconds without rt/cmd_vel before the base is stopped
  // run --can-udp LOCAL REMOTE [--can-host IP]: the wheels are two emulated CANopen drives on a
  // cannelloni UDP link to the onboard binary (rt/cmd_vel is then ignored); 0 = off.
  std::uint16_t canLocalPort{0}, canRemotePort{0};
  std::string canHost{"127.0.0.1"};
  std::string canBind{"127.0.0.1"};  // the drives' end binds this address only (loopback: unseen by the network)
  // run --pause-sensors AT S: no camera frame and no scan from sim time AT for S sim seconds (the
  // clock runs on), and sim.json says how long after the last of them the drives' targets were zero.
  double pauseSensorsAtS{0}, pauseSensorsForS{0};
  // run --run-dir DIR: the simulator's part of a run folder (ground_truth.tum, sim.json); empty = none.
  std::string runDir;
  // run --ready FILE: written (atomically) once the first camera frame and scan are out, for a
  // script that starts the robot then instead of after a guessed delay; empty = none.
  std::string readyFile;
  // drive
  std::string path;  // waypoints file (route.yaml or "x y" lines); empty = figure-eight
};

struct SimUsageError {
  std::string message;
};

// args without the program name. `defaultDataDir` is where worlds/ is looked for without --data.
std::variant<SimOptions, SimUsageError> parseSimCommandLine(const std::vector<std::string>& args,
                                                            const std::string& defaultDataDir);
const char* simUsageText();

}  // namespace explorb::sim
