// can_scenarios: the wheel-drive control path end to end on a real transport. The master is the
// onboard binary's own code (DriveSetup's SDO configuration, then MotorControlTask at 100 Hz on
// absolute deadlines); the two drives are the simulator's emulated CiA 402 drives, on their own
// socket of the same bus. Scenarios, in order:
//   start-up (SDO configuration, NMT start, enable sequence), SYNC rate and one RPDO per drive per
//   SYNC, odometry against the drives' own wheel angles, the 100 ms command watchdog, heartbeat
//   loss (quick stop, recovery), EMCY (quick stop, fault reset, recovery), garbage frames
//   (counted, harmless), and a clean stop (zero and shutdown).
// With --soak S only the start-up runs, then S seconds of motion while someone else floods the
// bus (the hil test runs cangen): passes when the master kept its 100 Hz cycle and counted the
// malformed frames that hit the drives' identifiers.
// --budget-ms sets motor_control's budget (1 ms, the task table's): under the VM's emulation a
// cycle takes longer, and three overruns in a row would stop the base for good, as they should.
//   can_scenarios --transport virtual|udp|socketcan [--interface vcan0] [--port P] [--sync-tolerance F]
//                 (--port: UDP ports P and P+1; default two ports free when it runs)
//                 [--soak S] [--budget-ms B] [--slack-ms M (added to every timing bound)]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "drivers/can/device/DriveSetup.hpp"
#include "drivers/can/transport/SocketCanTransport.hpp"
#include "drivers/can/transport/UdpTransport.hpp"
#include "drivers/can/transport/VirtualBus.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "realtime/time/Clock.hpp"
#include "sim_bridge/simulator/drives/DriveBus.hpp"

using namespace explorb;
using can::cia402::State;

namespace {

int failures = 0;
bool check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  std::fflush(stdout);
  if (!ok) ++failures;
  return ok;
}
[[gnu::format(printf, 1, 2)]] std::string fmt(const char* f, ...) {
  char buf[200];
  va_list args;
  va_start(args, f);
  std::vsnprintf(buf, sizeof buf, f, args);
  va_end(args);
  return buf;
}
void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "can_scenarios: %s\n", why.c_str());
  std::exit(2);
}

template <typename T>
std::unique_ptr<T> opened(std::variant<std::unique_ptr<T>, std::string>&& r) {
  if (auto* e = std::get_if<std::string>(&r)) die(*e);
  return std::move(std::get<0>(r));
}

// The drives' side: a thread stepping the DriveBus every millisecond; the main thread reads and
// injects under the lock (test code: the drives are not the real-time path under test).
class Drives {
 public:
  explicit Drives(can::Transport& bus) : bus_(bus) {
    for (can::canopen::NodeId n : {1, 2}) (void)bus_.add(sim::drives::DriveParams{.node = n});
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          (void)bus_.step(rt::monotonicNow());
        }
        sleepMs(1);
      }
    });
  }
  ~Drives() {
    stop_.store(true);
    thread_.join();
  }
  template <typename Fn>
  auto with(can::canopen::NodeId node, Fn&& fn) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return fn(*bus_.drive(node));
  }

 private:
  sim::drives::DriveBus bus_;
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The master's side: MotorControlTask run every 10 ms on absolute deadlines, as the scheduler does.
class Master {
 public:
  Master(can::Transport& bus, rt::Nanos budget) : task_(&bus, can::BaseControllerOptions{}, budget) {
    intervals_.reserve(100000);
    thread_ = std::thread([this] {
      timespec next{};
      clock_gettime(CLOCK_MONOTONIC, &next);
      while (!stop_.load()) {
        const rt::Nanos start = rt::monotonicNow();
        if (lastStart_ > 0 && intervals_.size() < intervals_.capacity())
          intervals_.push_back(rt::toMillis(start - lastStart_));
        lastStart_ = start;
        task_.run(rt::TaskContext{start, start});
        app::MotorStatus s;
        if (task_.status(s)) {
          const std::lock_guard<std::mutex> lock(mutex_);
          status_ = s;
        }
        // The scheduler's overrun policy: a late cycle skips to the current period, never runs
        // back to back to catch up.
        rt::Nanos due = rt::Nanos{next.tv_sec} * rt::kNanosPerSecond + next.tv_nsec + 10 * rt::kNanosPerMilli;
        const rt::Nanos now = rt::monotonicNow();
        if (due <= now) due += ((now - due) / (10 * rt::kNanosPerMilli) + 1) * 10 * rt::kNanosPerMilli;
        next.tv_sec = static_cast<time_t>(due / rt::kNanosPerSecond);
        next.tv_nsec = static_cast<long>(due % rt::kNanosPerSecond);
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
      }
    });
  }
  void stop() {
    if (!stop_.exchange(true)) thread_.join();
  }
  ~Master() { stop(); }
  void command(double v, double w) { task_.command({v, w, rt::monotonicNow()}); }
  app::MotorStatus status() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  void stopDrives() { task_.stopDrives(); }
  // Median start-to-start interval of the cycles so far (ms), and how many were longer than 1.5 periods.
  std::pair<double, std::size_t> period() {
    stop();
    std::vector<double> v = intervals_;
    std::sort(v.begin(), v.end());
    const auto late = static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [](double d) { return d > 15; }));
    return {v.empty() ? 0.0 : v[v.size() / 2], late};
  }

 private:
  app::MotorControlTask task_;
  std::mutex mutex_;
  app::MotorStatus status_;
  std::atomic<bool> stop_{false};
  std::vector<double> intervals_;  // written by the control thread only, read after it stopped
  rt::Nanos lastStart_{0};
  std::thread thread_;
};

// Waits up to `timeoutMs` for pred(); the milliseconds it took, or -1.
template <typename Pred>
double waitFor(Pred&& pred, int timeoutMs, double commandV = 0, Master* m = nullptr) {
  const rt::Nanos t0 = rt::monotonicNow();
  while (rt::toMillis(rt::monotonicNow() - t0) < timeoutMs) {
    if (m != nullptr) m->command(commandV, 0);
    if (pred()) return rt::toMillis(rt::monotonicNow() - t0);
    sleepMs(2);
  }
  return -1;
}

// Commands v for `ms` milliseconds at 20 Hz (fresher than the 100 ms watchdog).
void drive(Master& m, double v, int ms) {
  for (int t = 0; t < ms; t += 50) {
    m.command(v, 0);
    sleepMs(50);
  }
}

void soak(Master& master, double seconds) {
  const app::MotorStatus before = master.status();
  drive(master, 0.1, static_cast<int>(seconds * 1000));
  const app::MotorStatus after = master.status();
  const double cycles = static_cast<double>(after.counters.cycles - before.counters.cycles);
  check(cycles >= 0.9 * 100 * seconds,
        fmt("soak: %.0f control cycles in %.0f s under random traffic (100 Hz)", cycles, seconds));
  check(after.counters.malformed > before.counters.malformed,
        fmt("soak: %.0f malformed frames counted, mode %s, %.0f frames received by the master",
            static_cast<double>(after.counters.malformed - before.counters.malformed), can::toString(after.mode),
            static_cast<double>(after.bus.received - before.bus.received)));
}

struct Settings {
  // SYNCs the control loop may miss: a late cycle skips to the current period (the scheduler's
  // policy), and on the development VMs a bare clock_nanosleep loop is late for up to 25 % of its
  // releases (tests/timing). The period itself is checked by its median, within 2 %.
  double syncTolerance{0.3};
  double soakSeconds{0};
  rt::Nanos budget{rt::kNanosPerMilli};  // motor_control's, as in the task table
  // Added to every timing bound: these VMs' hosts stall a process for up to 240 ms (tests/timing),
  // more under TCG. The exact timing logic is unit-tested on a fake clock (CanDeviceTest); here
  // the bounds catch wiring errors, not milliseconds.
  double slackMs{100};
};

// Puts the master's bus in trouble (true) or back to good (false); null where the transport cannot
// be made to (UDP).
using BusFault = std::function<void(bool)>;

void scenarios(can::Transport& masterBus, can::Transport& drivesBus, const Settings& settings,
               const BusFault& faultBus) {
  Drives drives(drivesBus);
  sleepMs(50);  // the drives boot (boot-up heartbeats)
  const can::canopen::NodeId nodes[] = {1, 2};
  const std::string setup = can::configureDrives(masterBus, nodes);
  check(setup.empty(), "start-up: SDO configuration and NMT start" + (setup.empty() ? std::string() : ": " + setup));
  auto operational = [](auto& d) {
    return d.modeOfOperation() == 3 && d.nmtState() == can::canopen::NmtState::Operational;
  };
  check(waitFor([&] { return drives.with(1, operational) && drives.with(2, operational); }, 500) >= 0,
        "both drives operational in profile velocity mode");

  Master master(masterBus, settings.budget);
  const double enableMs = waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 2000);
  if (!check(enableMs >= 0, fmt("enable sequence: both drives operation enabled after %.0f ms", enableMs))) {
    const app::MotorStatus st = master.status();
    std::printf(
        "     master: base %s, left %s%s, right %s%s, %llu heartbeat losses, %llu quick stops, %llu frames in\n",
        can::toString(st.mode), can::cia402::toString(st.left.state), st.left.alive ? "" : " (no heartbeat)",
        can::cia402::toString(st.right.state), st.right.alive ? "" : " (no heartbeat)",
        static_cast<unsigned long long>(st.counters.heartbeatLosses),
        static_cast<unsigned long long>(st.counters.quickStops), static_cast<unsigned long long>(st.bus.received));
    std::printf("     EMCYs: left %u (last 0x%04X)%s, right %u (last 0x%04X)%s\n", st.left.emergencies,
                st.left.lastErrorCode, st.left.faulted ? " faulted" : "", st.right.emergencies, st.right.lastErrorCode,
                st.right.faulted ? " faulted" : "");
    std::printf("     drives: left %s cw 0x%04X, right %s cw 0x%04X\n",
                can::cia402::toString(drives.with(1, [](auto& d) { return d.state(); })),
                drives.with(1, [](auto& d) { return d.controlword(); }),
                can::cia402::toString(drives.with(2, [](auto& d) { return d.state(); })),
                drives.with(2, [](auto& d) { return d.controlword(); }));
  }
  if (settings.soakSeconds > 0) {
    soak(master, settings.soakSeconds);
    return;
  }

  // SYNC at 100 Hz, one RPDO per drive per SYNC, over 2 s of motion.
  const auto syncs0 = drives.with(1, [](auto& d) { return d.counters(); });
  const auto rpdo2a = drives.with(2, [](auto& d) { return d.counters().rpdos; });
  const double angle0 =
      drives.with(1, [](auto& d) { return d.wheelAngle(); }) + drives.with(2, [](auto& d) { return d.wheelAngle(); });
  const double x0 = master.status().odometry.x;
  const rt::Nanos t0 = rt::monotonicNow();
  drive(master, 0.1, 2000);
  const double seconds = rt::toSeconds(rt::monotonicNow() - t0);
  const auto syncs1 = drives.with(1, [](auto& d) { return d.counters(); });
  const auto rpdo2b = drives.with(2, [](auto& d) { return d.counters().rpdos; });
  // One SYNC per control cycle; the cycle's period is checked at the end (median start-to-start).
  const double cycles = static_cast<double>(master.status().counters.cycles);
  const double syncs = static_cast<double>(syncs1.syncs - syncs0.syncs);
  check(syncs >= seconds * 100 * (1 - settings.syncTolerance),
        fmt("SYNC: %.0f in %.1f s (%.1f Hz; 100 Hz less what host stalls skip, at most %.0f %%)", syncs, seconds,
            syncs / seconds, 100 * settings.syncTolerance));
  (void)cycles;
  const double perSync1 =
      static_cast<double>(syncs1.rpdos - syncs0.rpdos) / static_cast<double>(syncs1.syncs - syncs0.syncs);
  const double perSync2 = static_cast<double>(rpdo2b - rpdo2a) / static_cast<double>(syncs1.syncs - syncs0.syncs);
  check(std::fabs(perSync1 - 1) < 0.02 && std::fabs(perSync2 - 1) < 0.02,
        fmt("RPDO1 per SYNC: %.3f (left), %.3f (right)", perSync1, perSync2));
  sleepMs(100);  // the last TPDO2s arrive
  const double wheelX = (drives.with(1, [](auto& d) { return d.wheelAngle(); }) +
                         drives.with(2, [](auto& d) { return d.wheelAngle(); }) - angle0) /
                        2 * 0.035;
  const double odomX = master.status().odometry.x - x0;
  check(odomX > 0.15 && std::fabs(odomX - wheelX) < 0.005 + 0.02 * wheelX,
        fmt("odometry %.3f m, the drives' wheels turned %.3f m (0.1 m/s for %.1f s)", odomX, wheelX, seconds));

  // The command watchdog: commands stop, the targets are zero 100 ms (+ a cycle) after the last one.
  drive(master, 0.1, 300);
  master.command(0.1, 0);
  const rt::Nanos lastCommand = rt::monotonicNow();
  const bool moving = drives.with(1, [](auto& d) { return d.targetVelocity() != 0; });
  (void)waitFor([&] { return drives.with(1, [](auto& d) { return d.targetVelocity() == 0; }); }, 1000);
  const double sinceCommand = rt::toMillis(rt::monotonicNow() - lastCommand);
  check(moving && sinceCommand >= 90 && sinceCommand <= 130 + settings.slackMs,
        fmt("watchdog: targets zero %.0f ms after the last command (100 ms + a cycle)", sinceCommand));

  // Heartbeat loss: drive 2 goes quiet; the other quick-stops; both come back when it does.
  (void)waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 1000, 0.1, &master);
  drives.with(2, [](auto& d) {
    d.inject(sim::drives::Fault::StopHeartbeat);
    return 0;
  });
  const double lossMs = waitFor(
      [&] { return drives.with(1, [](auto& d) { return d.state() == State::QuickStopActive; }); }, 1000, 0.1, &master);
  check(lossMs >= 0 && lossMs <= 270 + settings.slackMs,
        fmt("heartbeat loss: the base quick-stopped %.0f ms after drive 2 went quiet (timeout 250 ms)", lossMs));
  // SPEC section 8's rule on the master's own clock: the consumer time plus one control period.
  const double ruleMs = rt::toMillis(master.status().counters.worstHeartbeatStop);
  check(ruleMs >= 250 && ruleMs <= 260 + settings.slackMs,
        fmt("heartbeat rule: quick stop %.0f ms after the lost drive's last heartbeat (250 + 10 ms)", ruleMs));
  drives.with(2, [](auto& d) {
    d.inject(sim::drives::Fault::Recover);
    return 0;
  });
  const double backMs = waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 2000, 0.1, &master);
  check(backMs >= 0, fmt("heartbeat back: running again after %.0f ms", backMs));

  // EMCY: drive 1 faults (over-current); the base stops, drive 1 is reset and both re-enabled.
  drives.with(1, [](auto& d) {
    d.inject(sim::drives::Fault::Emergency);
    return 0;
  });
  const double stopMs = waitFor(
      [&] { return drives.with(2, [](auto& d) { return d.state() == State::QuickStopActive; }); }, 1000, 0.1, &master);
  check(stopMs >= 0 && stopMs <= 200 + settings.slackMs,
        fmt("EMCY: the other drive quick-stopped after %.0f ms", stopMs));
  const double resetMs = waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 3000, 0.1, &master);
  check(resetMs >= 0 && master.status().left.emergencies >= 2,
        fmt("EMCY: fault reset and running again after %.0f ms (%.0f EMCYs: the fault and its reset)", resetMs,
            static_cast<double>(master.status().left.emergencies)));

  // The bus in trouble (SPEC section 8: error-passive, bus-off, down): the base quick-stops, and
  // moves again only after the bus has been good for the recovery time (500 ms).
  if (faultBus) {
    const auto faults0 = master.status().counters.busFaults;
    faultBus(true);
    const double busStopMs =
        waitFor([&] { return master.status().mode != can::BaseMode::Running; }, 1000, 0.1, &master);
    check(busStopMs >= 0 && busStopMs <= 20 + settings.slackMs,
          fmt("bus fault: the base stopped %.0f ms after the bus went bad", busStopMs));
    drive(master, 0.1, 300);
    faultBus(false);
    const double busBackMs =
        waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 5000, 0.1, &master);
    check(busBackMs >= 500 && master.status().counters.busFaults == faults0 + 1,
          fmt("bus fault: running again %.0f ms after the bus was good (500 ms of recovery at least), %.0f fault",
              busBackMs, static_cast<double>(master.status().counters.busFaults - faults0)));
  } else {
    std::printf("     (bus fault: this transport cannot be made to fail; the unit test covers the rule)\n");
  }

  // Drive 2 reboots (a power cycle: its set-up lost): the base stops, the master configures it
  // again by SDO, starts it and enables it, and the base runs on (SPEC section 8).
  (void)waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 2000, 0.1, &master);
  const auto reboots0 = master.status().counters.reboots;
  drives.with(2, [](auto& d) {
    d.inject(sim::drives::Fault::Reboot);
    return 0;
  });
  const double rebootStopMs = waitFor([&] { return master.status().counters.reboots > reboots0; }, 1000, 0.1, &master);
  check(rebootStopMs >= 0 && master.status().mode != can::BaseMode::Running,
        fmt("reboot: seen %.0f ms after drive 2 rebooted, the base stopped", rebootStopMs));
  const double rebootBackMs =
      waitFor([&] { return master.status().mode == can::BaseMode::Running; }, 5000, 0.1, &master);
  const bool setUp = drives.with(
      2, [](auto& d) { return d.modeOfOperation() == 3 && d.nmtState() == can::canopen::NmtState::Operational; });
  check(rebootBackMs >= 0 && setUp && master.status().counters.restartFailures == 0,
        fmt("reboot: drive 2 configured, started and enabled again, running after %.0f ms", rebootBackMs));

  // Garbage from drive 2: counted as malformed, nothing else happens.
  const auto malformed0 = master.status().counters.malformed;
  drives.with(2, [](auto& d) {
    d.inject(sim::drives::Fault::Garbage);
    return 0;
  });
  drive(master, 0.1, 300);
  const app::MotorStatus g = master.status();
  check(g.counters.malformed > malformed0 && g.mode == can::BaseMode::Running,
        fmt("garbage: %.0f malformed frames counted, still running",
            static_cast<double>(g.counters.malformed - malformed0)));

  // Clean stop: the task stops, the drives get zero and shutdown.
  const auto [median, late] = master.period();
  check(std::fabs(median - 10) <= 0.2,
        fmt("control period: median %.2f ms (10 ms within 2 %%), %.0f cycles late by half a period or more", median,
            static_cast<double>(late)));
  master.stopDrives();
  const double offMs = waitFor(
      [&] {
        return drives.with(1, [](auto& d) {
          return d.targetVelocity() == 0 && d.state() != State::OperationEnabled;
        }) && drives.with(2, [](auto& d) { return d.targetVelocity() == 0 && d.state() != State::OperationEnabled; });
      },
      500);
  check(offMs >= 0, "stop: both drives at zero and out of operation enabled");
}

// Two UDP ports free on 127.0.0.1 now: bound to port 0 (the kernel's choice from its ephemeral
// range, not reused at once) and released, so that tests running side by side never share one.
std::pair<std::uint16_t, std::uint16_t> freeUdpPorts() {
  std::uint16_t ports[2]{};
  int fds[2]{-1, -1};
  for (int k = 0; k < 2; ++k) {
    fds[k] = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (fds[k] < 0 || ::bind(fds[k], reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(fds[k], reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      die("no free UDP port on 127.0.0.1");
    }
    ports[k] = ntohs(a.sin_port);
  }
  for (int fd : fds) ::close(fd);
  return {ports[0], ports[1]};
}

}  // namespace

int main(int argc, char** argv) {
  std::string transport = "virtual", interface = "vcan0";
  int port = 0;
  Settings settings;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--transport") == 0)
      transport = argv[i + 1];
    else if (std::strcmp(argv[i], "--interface") == 0)
      interface = argv[i + 1];
    else if (std::strcmp(argv[i], "--port") == 0)
      port = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--sync-tolerance") == 0)
      settings.syncTolerance = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--soak") == 0)
      settings.soakSeconds = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--budget-ms") == 0)
      settings.budget = rt::fromMillis(std::atof(argv[i + 1]));
    else if (std::strcmp(argv[i], "--slack-ms") == 0)
      settings.slackMs = std::atof(argv[i + 1]);
    else
      die(std::string("unknown option ") + argv[i]);
  }
  std::printf("== CAN scenarios on the %s transport\n", transport.c_str());
  if (transport == "virtual") {
    can::VirtualBus bus;
    auto& a = bus.connect(1024);
    auto& b = bus.connect(1024);
    // Error-passive: the master's frames still go out (its quick stop reaches the drives).
    scenarios(a, b, settings,
              [&a](bool bad) { a.setState(bad ? can::BusState::ErrorPassive : can::BusState::Active); });
  } else if (transport == "udp") {
    const auto [pa, pb] =
        port == 0 ? freeUdpPorts() : std::pair{static_cast<std::uint16_t>(port), static_cast<std::uint16_t>(port + 1)};
    std::printf("   CAN over UDP on 127.0.0.1 ports %u and %u\n", unsigned{pa}, unsigned{pb});
    auto a = opened(can::UdpTransport::open({"127.0.0.1", pa, "127.0.0.1", pb}));
    auto b = opened(can::UdpTransport::open({"127.0.0.1", pb, "127.0.0.1", pa}));
    scenarios(*a, *b, settings, nullptr);
  } else if (transport == "socketcan") {
    auto a = opened(can::SocketCanTransport::open({interface, {}, false}));
    auto b = opened(can::SocketCanTransport::open({interface, {}, false}));
    // The interface taken down and up again (in the VM: root, a vcan of its own).
    scenarios(*a, *b, settings, [&interface](bool bad) {
      const std::string cmd = "ip link set " + interface + (bad ? " down" : " up");
      if (std::system(cmd.c_str()) != 0) std::printf("     (%s failed)\n", cmd.c_str());
    });
  } else {
    die("--transport must be virtual, udp or socketcan");
  }
  std::printf("%s\n", failures == 0 ? "all scenarios passed" : "scenarios FAILED");
  return failures == 0 ? 0 : 1;
}
