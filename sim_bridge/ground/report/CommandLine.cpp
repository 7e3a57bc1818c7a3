#include "sim_bridge/ground/report/CommandLine.hpp"

#include <charconv>
#include <cstdint>

namespace explorb::report {

const char* reportUsageText() {
  return "usage: explorb-report RUN_DIR [--world house|bookstore|procedural|FILE.world] [--data DIR] [--seed N]\n"
         "  Evaluates a simulated run off the robot: reads RUN_DIR's trajectory.tum and ground_truth.tum\n"
         "  (required), pose_graph.g2o, robot.json, timing.json and sim.json (optional), and writes\n"
         "  RUN_DIR/metrics.json (ATE, the robot's and the simulator's summaries, budget misses) and\n"
         "  RUN_DIR/map.png (the world's map with the ground truth, the estimate and the pose graph).\n"
         "  --world, --data and --seed as for explorb-sim: the world the run was simulated in.\n"
         "--world defaults to the house when the AWS worlds are found, else the built-in procedural world.\n"
         "--data (the folder holding worlds/) defaults to $EXPLORB_DATA_DIR, else the source tree's ../shared/data.\n"
         "Exit codes: 0 ok, 1 an input file is missing or malformed (or an output cannot be written), 2 bad command "
         "line.\n";
}

std::variant<ReportOptions, UsageError> parseReportCommandLine(const std::vector<std::string>& args,
                                                               const std::string& defaultDataDir) {
  ReportOptions o;
  o.world.dataDir = defaultDataDir;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
      return o;
    }
    const bool takesValue = a == "--world" || a == "--data" || a == "--seed";
    if (takesValue) {
      const char* form = a == "--world"  ? "--world house|bookstore|procedural|FILE.world"
                         : a == "--data" ? "--data DIR (the folder holding worlds/)"
                                         : "--seed N (0..4294967295)";
      if (i + 1 >= args.size() || args[i + 1].empty()) return UsageError{a + " expects a value: " + form};
      const std::string& v = args[++i];
      if (a == "--world") {
        o.world.name = v;
      } else if (a == "--data") {
        o.world.dataDir = v;
      } else {
        std::uint32_t seed = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), seed);
        if (ec != std::errc() || end != v.data() + v.size())
          return UsageError{"bad value for --seed: expected " + std::string(form)};
        o.world.seed = seed;
      }
    } else if (!a.empty() && a[0] == '-') {
      return UsageError{"unknown option '" + a + "'"};
    } else if (o.runDir.empty()) {
      if (a.empty()) return UsageError{"an empty RUN_DIR"};
      o.runDir = a;
    } else {
      return UsageError{"one RUN_DIR expected, got '" + o.runDir + "' and '" + a + "'"};
    }
  }
  if (o.runDir.empty()) return UsageError{"no RUN_DIR given"};
  return o;
}

}  // namespace explorb::report
