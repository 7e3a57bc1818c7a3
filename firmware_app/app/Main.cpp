// explorb: the onboard binary. Composition root: command line, configuration, deployment, run.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "firmware_app/app/CommandLine.hpp"
#include "firmware_app/app/Report.hpp"
#include "firmware_app/app/RunFolder.hpp"
#include "firmware_app/app/Version.hpp"
#include "firmware_app/config/ConfigLoader.hpp"
#include "firmware_app/topology/Deployment.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;

constexpr int kExitMissionFailed = 3;

enum class Stop { Signal, Duration, Mission };

// Waits for SIGINT/SIGTERM, until `seconds` have passed (0 = no limit) or until the mission ends,
// printing a progress line and writing a checkpoint of the run folder every 5 s. The signals are blocked in every
// thread (the workers inherit the mask), so only this wait receives them.
Stop waitForStop(const sigset_t& signals, double seconds, explorb::app::Deployment& d,
                 explorb::app::Checkpoints& checkpoints) {
  using namespace explorb;
  const rt::Nanos start = rt::monotonicNow();
  bool reported = false;
  const rt::Nanos end = start + rt::fromSeconds(seconds);
  rt::Nanos nextProgress = start + 5 * rt::kNanosPerSecond;
  for (;;) {
    const rt::Nanos now = rt::monotonicNow();
    if (seconds > 0 && now >= end) return Stop::Duration;
    if (d.navigation().ended() != app::MissionEnd::None) return Stop::Mission;
    app::RunSummary sofar{"running", rt::toSeconds(now - start), rt::toSeconds(d.missionClock().now())};
    if (const std::string e = checkpoints.poll(d, sofar); !e.empty() && !reported) {
      std::cerr << "explorb: run folder checkpoint: " << e << " (the run goes on)\n";
      reported = true;
    }
    if (now >= nextProgress) {
      app::printProgress(std::cout, d, rt::toSeconds(now - start));
      nextProgress += 5 * rt::kNanosPerSecond;
    }
    rt::Nanos left = 100 * rt::kNanosPerMilli;
    if (seconds > 0) left = std::min(left, end - now);
    const timespec ts{0, static_cast<long>(left)};
    const int sig = sigtimedwait(&signals, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) return Stop::Signal;
  }
}

// After the route: waits (the base held still) until no loop work is out, at most `seconds`.
// True when a signal came meanwhile.
bool finishLoopWork(const sigset_t& signals, const explorb::app::Deployment& d, double seconds) {
  using namespace explorb;
  const rt::Nanos end = rt::monotonicNow() + rt::fromSeconds(seconds);
  if (d.tracking().counters().loopWorkOut.load())
    std::cout << "route done; waiting for the loop's global BA\n" << std::flush;
  while (d.tracking().counters().loopWorkOut.load() && rt::monotonicNow() < end) {
    const timespec ts{0, 100 * 1000 * 1000};
    const int sig = sigtimedwait(&signals, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) return true;
  }
  if (d.tracking().counters().loopWorkOut.load())
    std::cout << "the global BA did not finish within " << seconds << " s\n";
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace explorb::app;
  const auto parsed = parseCommandLine(std::vector<std::string>(argv + 1, argv + argc));
  if (const auto* err = std::get_if<UsageError>(&parsed)) {
    std::cerr << "explorb: " << err->message << "\n";
    return kExitBadInput;
  }
  const CommandLine& cl = std::get<CommandLine>(parsed);
  if (cl.help) {
    std::cout << usageText();
    return kExitOk;
  }
  if (cl.version) {
    std::cout << "explorb " << kVersion << "\n";
    return kExitOk;
  }

  Options options;
  if (!cl.configPath.empty()) {
    auto loaded = loadConfigFile(cl.configPath);
    if (const auto* err = std::get_if<ConfigError>(&loaded)) {
      std::cerr << "explorb: bad configuration: " << err->message << "\nnothing was started.\n";
      return kExitBadInput;
    }
    options = std::get<Options>(loaded);
  }
  if (cl.durationS) options.run.durationS = *cl.durationS;
  if (cl.selfCheck && options.run.durationS <= 0) {
    std::cerr << "explorb: --self-check needs a duration > 0 s (run.duration_s or --duration)\n";
    return kExitBadInput;
  }

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::cout << "explorb " << kVersion << (cl.selfCheck ? " self-check" : "") << ", configuration "
            << (cl.configPath.empty() ? "(built-in defaults)" : cl.configPath) << ":\n";
  options.print(std::cout);

  Deployment deployment(options);
  if (const std::string err = deployment.start(); !err.empty()) {
    std::cerr << "explorb: start-up failed: " << err << "\n";
    return kExitBadInput;
  }
  printStartup(std::cout, deployment);
  std::cout << "running " << (options.run.durationS > 0 ? std::to_string(options.run.durationS) + " s" : "until Ctrl-C")
            << "...\n"
            << std::flush;
  const explorb::rt::Nanos runStart = explorb::rt::monotonicNow();
  explorb::app::Checkpoints checkpoints(options.run.outputDir, 5.0);
  const Stop why = waitForStop(signals, options.run.durationS, deployment, checkpoints);
  bool interrupted = why == Stop::Signal;
  if (why == Stop::Mission && deployment.navigation().ended() == MissionEnd::RouteDone) {
    // As ORB-SLAM2 at shutdown: a closed loop's global BA finishes and is merged before the map is written.
    interrupted = finishLoopWork(signals, deployment, options.run.finishTimeoutS);
  }
  if (interrupted) deployment.navigation().requestStop(MissionEnd::Stopped);
  RunSummary summary;
  summary.endReason = why == Stop::Mission ? toString(deployment.navigation().ended())
                      : interrupted        ? "stopped"
                                           : "duration";
  summary.wallTimeS = explorb::rt::toSeconds(explorb::rt::monotonicNow() - runStart);
  summary.simTimeS = explorb::rt::toSeconds(deployment.missionClock().now());
  if (options.clock.source == ClockSource::Monotonic) summary.simTimeS = summary.wallTimeS;
  std::cout << "run ended: " << summary.endReason << " after " << summary.wallTimeS << " s (mission clock "
            << summary.simTimeS << " s)\n";
  deployment.stop();

  printTiming(std::cout, deployment.scheduler());
  printSlam(std::cout, deployment);
  OverrunEvent ev;
  int shown = 0;
  while (deployment.nextOverrun(ev)) {
    if (++shown <= 10) {
      std::cout << "budget overrun: " << ev.task->name << " took " << explorb::rt::toMillis(ev.exec) << " ms (budget "
                << explorb::rt::toMillis(ev.task->budget) << " ms; its own CPU time " << explorb::rt::toMillis(ev.cpu)
                << " ms)\n";
    }
  }
  if (shown > 10) std::cout << "... and " << shown - 10 << " more budget overruns\n";
  if (!options.run.outputDir.empty()) {
    const auto written = writeRunFolder(options.run.outputDir, deployment, summary);
    if (const auto* e = std::get_if<std::string>(&written)) {
      std::cerr << "explorb: run folder: " << *e << "\n";
      return kExitCheckFailed;
    }
    std::cout << "run folder " << options.run.outputDir << ":";
    for (const std::string& f : std::get<std::vector<std::string>>(written)) std::cout << " " << f;
    std::cout << "\n";
  }
  const MissionEnd end = deployment.navigation().ended();
  if (end == MissionEnd::TrackingLost || end == MissionEnd::SimulatorLost) return kExitMissionFailed;

  if (!cl.selfCheck) return kExitOk;
  if (interrupted) {
    std::cout << "self-check interrupted\n";
    return kExitCheckFailed;
  }
  bool pass = true;
  std::cout << "checks:\n";
  for (const Check& c : selfChecks(deployment, deployment.ranSeconds())) {
    std::cout << "  " << (c.ok ? "[ ok ] " : "[FAIL] ") << c.what << "\n";
    pass = pass && c.ok;
  }
  for (const std::string& w : selfWarnings(deployment)) std::cout << "  [warn] " << w << "\n";
  std::cout << "self-check: " << (pass ? "PASS" : "FAIL") << "\n";
  return pass ? kExitOk : kExitCheckFailed;
}
