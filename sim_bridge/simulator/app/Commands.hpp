#pragma once
// explorb-sim's commands. Each returns the process exit code (0 ok, 1 failed) and prints why.
#include "sim_bridge/simulator/app/CommandLine.hpp"
#include "sim_bridge/simulator/app/WorldSetup.hpp"

namespace explorb::sim {

int renderCommand(const SimOptions& options, const LoadedWorld& world);
int runCommand(const SimOptions& options, const LoadedWorld& world);
int driveCommand(const SimOptions& options, const LoadedWorld& world);
int routeCommand(const SimOptions& options, const LoadedWorld& world);

}  // namespace explorb::sim
