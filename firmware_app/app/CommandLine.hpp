#pragma once
// The onboard binary's command line.
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace explorb::app {

struct CommandLine {
  bool help{false};
  bool version{false};
  bool selfCheck{false};
  std::string configPath;           // empty: built-in defaults
  std::optional<double> durationS;  // overrides run.duration_s
};

struct UsageError {
  std::string message;
};

std::variant<CommandLine, UsageError> parseCommandLine(const std::vector<std::string>& args);
const char* usageText();

}  // namespace explorb::app
