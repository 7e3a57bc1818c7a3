#pragma once
// explorb-report's command line: RUN_DIR [--world house|bookstore|procedural|PATH.world] [--data DIR]
// [--seed N]. The world options mean what they mean to explorb-sim (sim::WorldChoice: the same
// default world, data folder and procedural seed), so that the report is drawn in the world the
// run was simulated in. A bad one is a usage error (exit 2) naming it and the expected form.
#include <string>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/app/WorldSetup.hpp"

namespace explorb::report {

struct ReportOptions {
  std::string runDir;
  sim::WorldChoice world;
  bool help{false};
};

struct UsageError {
  std::string message;
};

// args without the program name; `defaultDataDir` is where worlds/ is looked for without --data.
[[nodiscard]] std::variant<ReportOptions, UsageError> parseReportCommandLine(const std::vector<std::string>& args,
                                                                             const std::string& defaultDataDir);
[[nodiscard]] const char* reportUsageText();

}  // namespace explorb::report
