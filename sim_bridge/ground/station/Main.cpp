// explorb-gs: the ground station. Watches, records, plays back, draws and commands a robot over DDS.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "drivers/formats/CommandLine.hpp"
#include "sim_bridge/ground/station/Recording.hpp"
#include "sim_bridge/ground/station/Views.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

const char* kUsage =
    "usage: explorb-gs [--domain N] COMMAND ...\n"
    "  watch [--seconds S]                       live view of state, timing and health\n"
    "  record FILE.mcap [--seconds S]            record every topic (MCAP, ROS 2 profile) until Ctrl-C or S\n"
    "  play FILE.mcap [--rate R] [--wait-readers S]  publish a recording again (R 0 = as fast as possible)\n"
    "  snapshot DIR [--seconds S]                draw the latest map, pose graph and frontiers into DIR/snapshot.png\n"
    "  command start|pause|resume|stop|return    send a mission command (exit 1 if no robot acknowledged it)\n"
    "--domain defaults to $EXPLORB_DDS_DOMAIN or 0. Configuration: the embedded localhost-only one, then\n"
    "$CYCLONEDDS_URI. Exit codes: 0 ok, 1 the operation failed, 2 bad command line.\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-gs: %s\n%s", why.c_str(), kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace explorb;
  namespace cli = formats::cli;
  // A DDS domain id as Cyclone takes it (0..232), from the environment or --domain.
  constexpr std::uint64_t kMaxDomain = 232;
  const auto domainOf = [](const std::string& s) { return cli::unsignedInteger(s, 0, kMaxDomain); };
  std::uint32_t domain = 0;
  if (const char* env = std::getenv("EXPLORB_DDS_DOMAIN"); env != nullptr) {
    const auto d = domainOf(env);
    if (!d) return usage("EXPLORB_DDS_DOMAIN: expected a domain id in 0..232, got \"" + std::string(env) + "\"");
    domain = static_cast<std::uint32_t>(*d);
  }
  double seconds = 0, rate = 1.0, waitReaders = 0;
  bool help = false;
  std::vector<std::string> positional;
  cli::Parser line;
  line.stopFlag("-h,--help", help);
  line.option("--domain", 1, "--domain needs a domain id in 0..232", [&domain, domainOf](const cli::Values& v) {
    const auto d = domainOf(v[0]);
    if (d) domain = static_cast<std::uint32_t>(*d);
    return d ? "" : "--domain: expected a domain id in 0..232, got \"" + v[0] + "\"";
  });
  for (auto [name, target] : {std::pair{"--seconds", &seconds}, {"--rate", &rate}, {"--wait-readers", &waitReaders}}) {
    const std::string why = std::string(name) + " needs a non-negative number";
    line.option(name, 1, why, [target, why](const cli::Values& v) {
      const std::optional<double> x = cli::number(v[0], 0, std::numeric_limits<double>::infinity());
      if (x) *target = *x;
      return x ? "" : why;
    });
  }
  const std::string error = line.parse({argv + 1, argv + argc}, [&positional](const std::string& a) {
    if (a.rfind("--", 0) == 0) return "unknown option " + a;
    positional.push_back(a);
    return std::string();
  });
  if (!error.empty()) return usage(error);
  if (help) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (positional.empty()) return usage("no command given");
  const std::string cmd = positional[0];
  auto needs = [&](std::size_t n) { return positional.size() == n; };

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  auto created = dds::Participant::create({domain, {}});
  if (auto* s = std::get_if<dds::Status>(&created)) {
    std::fprintf(stderr, "explorb-gs: %s\n", s->message().c_str());
    return 1;
  }
  const dds::Participant& p = std::get<dds::Participant>(created);

  if (cmd == "watch" && needs(1)) {
    const std::string e = gs::watch(p, seconds, g_stop);
    if (!e.empty()) std::fprintf(stderr, "explorb-gs watch: %s\n", e.c_str());
    return e.empty() ? 0 : 1;
  }
  if (cmd == "record" && needs(2)) {
    const gs::RecordResult r = gs::record(p, positional[1], seconds, g_stop);
    if (!r.error.empty()) {
      std::fprintf(stderr, "explorb-gs record: %s\n", r.error.c_str());
      return 1;
    }
    std::printf("recorded %llu messages on %u topics into %s\n", static_cast<unsigned long long>(r.messages),
                r.topicsWithData, positional[1].c_str());
    return 0;
  }
  if (cmd == "play" && needs(2)) {
    const gs::PlayResult r = gs::play(p, positional[1], {rate, waitReaders}, g_stop);
    if (!r.error.empty()) {
      std::fprintf(stderr, "explorb-gs play: %s: %s\n", positional[1].c_str(), r.error.c_str());
      return 1;
    }
    std::printf(
        "played %llu messages (%u channels skipped: not in the topic table; %llu messages undecodable, skipped; "
        "%llu log-time gaps over 10 s cut)\n",
        static_cast<unsigned long long>(r.messages), r.skippedChannels, static_cast<unsigned long long>(r.undecodable),
        static_cast<unsigned long long>(r.gapsCut));
    return 0;
  }
  if (cmd == "snapshot" && needs(2)) {
    const gs::SnapshotResult r = gs::snapshot(p, positional[1], seconds > 0 ? seconds : 3.0);
    if (!r.error.empty()) {
      std::fprintf(stderr, "explorb-gs snapshot: %s\n", r.error.c_str());
      return 1;
    }
    std::printf("wrote %s (map %s, pose graph %s, frontiers %s)\n", r.png.c_str(), r.map ? "yes" : "placeholder",
                r.graph ? "yes" : "placeholder", r.frontiers ? "yes" : "placeholder");
    return 0;
  }
  if (cmd == "command" && needs(2)) {
    static const char* names[] = {"start", "pause", "resume", "stop", "return"};
    for (int k = 0; k < 5; ++k) {
      if (positional[1] == names[k]) {
        const gs::CommandResult r =
            gs::sendCommand(p, static_cast<dds::CommandKind>(k + 1), seconds > 0 ? seconds : 3.0);
        if (!r.error.empty()) {
          std::fprintf(stderr, "explorb-gs command: %s\n", r.error.c_str());
          return 1;
        }
        std::printf("command %s %s\n", names[k],
                    r.delivered ? "acknowledged by the robot" : "sent, but no robot acknowledged it");
        return r.delivered ? 0 : 1;
      }
    }
    return usage("command must be start, pause, resume, stop or return, got '" + positional[1] + "'");
  }
  return usage("unknown command or wrong arguments: " + cmd);
}
