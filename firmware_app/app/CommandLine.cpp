#include "firmware_app/app/CommandLine.hpp"

#include <cmath>
#include <cstdlib>

namespace explorb::app {

const char* usageText() {
  return "usage: explorb [--config FILE] [--self-check] [--duration SECONDS]\n"
         "       explorb --help | --version\n"
         "\n"
         "The explorb-rt onboard binary: starts the real-time workers of the task table and runs them.\n"
         "\n"
         "  --config FILE       YAML configuration (see firmware_app/config/explorb.yaml; defaults without)\n"
         "  --self-check        run for run.duration_s, print each task's timing against its budget and\n"
         "                      the start-up checks, exit 0 when every check passes, 1 otherwise\n"
         "  --duration SECONDS  override run.duration_s (0 without --self-check: until Ctrl-C)\n"
         "  --help              this text\n"
         "  --version           the version\n"
         "\n"
         "Exit codes: 0 ok, 1 a self-check failed (or the run folder could not be written), 2 bad command\n"
         "line or configuration, 3 the mission failed (tracking lost for good, or the simulator went away).\n";
}

std::variant<CommandLine, UsageError> parseCommandLine(const std::vector<std::string>& args) {
  CommandLine cl;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::optional<std::string> {
      if (i + 1 >= args.size()) return std::nullopt;
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      cl.help = true;
    } else if (a == "--version") {
      cl.version = true;
    } else if (a == "--self-check") {
      cl.selfCheck = true;
    } else if (a == "--config") {
      const auto v = value();
      if (!v) return UsageError{"--config needs a FILE argument"};
      cl.configPath = *v;
    } else if (a == "--duration") {
      const auto v = value();
      if (!v) return UsageError{"--duration needs a SECONDS argument"};
      char* end = nullptr;
      const double d = std::strtod(v->c_str(), &end);
      if (v->empty() || *end != '\0' || !std::isfinite(d) || d < 0 || d > 86400) {
        return UsageError{"--duration: expected a number of seconds in 0..86400, got \"" + *v + "\""};
      }
      cl.durationS = d;
    } else {
      return UsageError{"unknown argument \"" + a + "\" (see --help)"};
    }
  }
  return cl;
}

}  // namespace explorb::app
