// explorb: the onboard binary. Composition root: command line, configuration, deployment, run.
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "firmware_app/app/CommandLine.hpp"
#include "firmware_app/app/Report.hpp"
#include "firmware_app/app/Version.hpp"
#include "firmware_app/config/ConfigLoader.hpp"
#include "firmware_app/topology/Deployment.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;

// Waits for SIGINT/SIGTERM or until `seconds` have passed (0 = no limit). The signals are blocked
// in every thread (the workers inherit the mask), so only this wait receives them.
bool waitForStop(const sigset_t& signals, double seconds) {
  const explorb::rt::Nanos end = explorb::rt::monotonicNow() + explorb::rt::fromSeconds(seconds);
  for (;;) {
    explorb::rt::Nanos left = seconds > 0 ? end - explorb::rt::monotonicNow() : explorb::rt::kNanosPerSecond;
    if (seconds > 0 && left <= 0) return false;
    const timespec ts{static_cast<time_t>(left / explorb::rt::kNanosPerSecond),
                      static_cast<long>(left % explorb::rt::kNanosPerSecond)};
    const int sig = sigtimedwait(&signals, nullptr, &ts);
    if (sig == SIGINT || sig == SIGTERM) return true;
  }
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
            << "...\n" << std::flush;
  const bool interrupted = waitForStop(signals, options.run.durationS);
  deployment.stop();

  printTiming(std::cout, deployment.scheduler());
  printSlam(std::cout, deployment);
  OverrunEvent ev;
  int shown = 0;
  while (deployment.nextOverrun(ev)) {
    if (++shown <= 10) {
      std::cout << "budget overrun: " << ev.task->name << " took " << explorb::rt::toMillis(ev.exec)
                << " ms (budget " << explorb::rt::toMillis(ev.task->budget) << " ms)\n";
    }
  }
  if (shown > 10) std::cout << "... and " << shown - 10 << " more budget overruns\n";

  if (!cl.selfCheck) return kExitOk;
  if (interrupted) {
    std::cout << "self-check interrupted\n";
    return kExitCheckFailed;
  }
  bool pass = true;
  std::cout << "checks:\n";
  for (const Check& c : selfChecks(deployment, options.run.durationS)) {
    std::cout << "  " << (c.ok ? "[ ok ] " : "[FAIL] ") << c.what << "\n";
    pass = pass && c.ok;
  }
  std::cout << "self-check: " << (pass ? "PASS" : "FAIL") << "\n";
  return pass ? kExitOk : kExitCheckFailed;
}
