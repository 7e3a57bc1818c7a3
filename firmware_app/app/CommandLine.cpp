#include "firmware_app/app/CommandLine.hpp"

#include "drivers/formats/CommandLine.hpp"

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
  formats::cli::Parser p;
  p.flag("-h,--help", cl.help);  // not a stop: a mistake anywhere on the line still counts
  p.flag("--version", cl.version);
  p.flag("--self-check", cl.selfCheck);
  p.text("--config", cl.configPath, "--config needs a FILE argument");
  p.option("--duration", 1, "--duration needs a SECONDS argument", [&cl](const formats::cli::Values& v) {
    cl.durationS = formats::cli::number(v[0], 0, 86400);
    return cl.durationS ? "" : "--duration: expected a number of seconds in 0..86400, got \"" + v[0] + "\"";
  });
  const std::string error =
      p.parse(args, [](const std::string& a) { return "unknown argument \"" + a + "\" (see --help)"; });
  if (!error.empty()) return UsageError{error};
  return cl;
}

}  // namespace explorb::app
