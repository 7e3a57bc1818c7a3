// explorb-sim: the simulator bridge. Loads a world and, by command, renders one view (render),
// runs it live over DDS for the onboard binary (run), or records a scripted drive as a TUM RGB-D
// dataset (drive), or writes the waypoints of a drive as a route file for the robot (route).
#include <cstdio>
#include <string>
#include <vector>

#include "sim_bridge/simulator/app/Commands.hpp"

int main(int argc, char** argv) {
  using namespace explorb::sim;
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::printf("%s", simUsageText());
    return 0;
  }
  auto parsed = parseSimCommandLine(args, defaultDataDir(EXPLORB_DEFAULT_DATA_DIR));
  if (auto* e = std::get_if<SimUsageError>(&parsed)) {
    std::fprintf(stderr, "explorb-sim: %s\n%s", e->message.c_str(), simUsageText());
    return 2;
  }
  const SimOptions& options = std::get<SimOptions>(parsed);
  auto loaded = setUpWorld(options.world);
  if (auto* e = std::get_if<std::string>(&loaded)) {
    std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
    return 1;
  }
  const LoadedWorld& world = *std::get<std::unique_ptr<LoadedWorld>>(loaded);
  switch (options.command) {
    case SimCommand::Render:
      return renderCommand(options, world);
    case SimCommand::Run:
      return runCommand(options, world);
    case SimCommand::Drive:
      return driveCommand(options, world);
    case SimCommand::Route:
      return routeCommand(options, world);
  }
  return 1;
}
