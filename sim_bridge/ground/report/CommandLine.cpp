#include "sim_bridge/ground/report/CommandLine.hpp"

#include <cstdint>
#include <functional>
#include <optional>

#include "drivers/formats/CommandLine.hpp"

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
  namespace cli = formats::cli;
  ReportOptions o;
  o.world.dataDir = defaultDataDir;
  cli::Parser p;
  p.stopFlag("-h,--help", o.help);
  // Each value is required, and not empty: "--world ''" is a missing value too.
  auto value = [&p](const std::string& name, const std::string& form,
                    std::function<std::string(const std::string&)> read) {
    const std::string missing = name + " expects a value: " + form;
    p.option(name, 1, missing, [missing, read](const cli::Values& v) { return v[0].empty() ? missing : read(v[0]); });
  };
  value("--world", "--world house|bookstore|procedural|FILE.world", [&o](const std::string& v) {
    o.world.name = v;
    return "";
  });
  value("--data", "--data DIR (the folder holding worlds/)", [&o](const std::string& v) {
    o.world.dataDir = v;
    return "";
  });
  value("--seed", "--seed N (0..4294967295)", [&o](const std::string& v) -> std::string {
    const std::optional<std::uint64_t> seed = cli::unsignedInteger(v, 0, 0xFFFFFFFF);
    if (!seed) return "bad value for --seed: expected --seed N (0..4294967295)";
    o.world.seed = static_cast<std::uint32_t>(*seed);
    return "";
  });
  const std::string error = p.parse(args, [&o](const std::string& a) -> std::string {
    if (!a.empty() && a[0] == '-') return "unknown option '" + a + "'";
    if (!o.runDir.empty()) return "one RUN_DIR expected, got '" + o.runDir + "' and '" + a + "'";
    if (a.empty()) return "an empty RUN_DIR";
    o.runDir = a;
    return "";
  });
  if (!error.empty()) return UsageError{error};
  if (o.help) return o;
  if (o.runDir.empty()) return UsageError{"no RUN_DIR given"};
  return o;
}

}  // namespace explorb::report
