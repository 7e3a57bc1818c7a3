// explorb-bench-can: the wheel-drive control loop's timing on a real transport (a timed tool).
//   - jitter: motor_control run at 100 Hz on absolute deadlines (SCHED_FIFO 80 when allowed), start
//     minus release per cycle, next to a bare clock_nanosleep loop at the same rate in the same run
//     (the peer: what the machine itself gives);
//   - command-to-wire latency: a new velocity command handed to the task, until the RPDO1 carrying
//     it is read off the bus on the drives' side (includes the wait for the next 10 ms cycle).
//   explorb-bench-can --transport udp|socketcan [--interface vcan0] [--seconds S]
// In the hil VM (TCG) the figures are emulated time: report them marked as such.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/device/DriveSetup.hpp"
#include "drivers/can/protocol/Pdo.hpp"
#include "drivers/can/transport/SocketCanTransport.hpp"
#include "drivers/can/transport/UdpTransport.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "realtime/time/Clock.hpp"
#include "sim_bridge/simulator/drives/EmulatedDrive.hpp"

using namespace explorb;

namespace {

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "explorb-bench-can: %s\n", why.c_str());
  std::exit(2);
}

void realtimeThread() {
  sched_param p{};
  p.sched_priority = 80;
  (void)pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);  // best effort: unprivileged runs stay SCHED_OTHER
}

void nextPeriod(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1'000'000'000) {
    t.tv_nsec -= 1'000'000'000;
    ++t.tv_sec;
  }
}
rt::Nanos toNanos(const timespec& t) { return rt::Nanos{t.tv_sec} * rt::kNanosPerSecond + t.tv_nsec; }

struct Stats {
  double p50, p99, max;
};
Stats stats(std::vector<double> v) {
  if (v.empty()) return {0, 0, 0};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)], v.back()};
}

// A 100 Hz loop on absolute deadlines calling body(release); returns start - release per cycle, ms.
template <typename Body>
std::vector<double> periodic(double seconds, std::atomic<bool>& stop, Body&& body) {
  realtimeThread();
  std::vector<double> jitter;
  jitter.reserve(static_cast<std::size_t>(seconds * 100) + 16);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const rt::Nanos end = toNanos(next) + rt::fromSeconds(seconds);
  while (!stop.load() && toNanos(next) < end) {
    nextPeriod(next, 10'000'000);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const rt::Nanos now = rt::monotonicNow();
    jitter.push_back(rt::toMillis(now - toNanos(next)));
    body(now);
  }
  return jitter;
}

}  // namespace

int main(int argc, char** argv) {
  std::string transport = "udp", interface = "vcan0";
  double seconds = 10;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--transport") == 0)
      transport = argv[i + 1];
    else if (std::strcmp(argv[i], "--interface") == 0)
      interface = argv[i + 1];
    else if (std::strcmp(argv[i], "--seconds") == 0)
      seconds = std::atof(argv[i + 1]);
    else
      die(std::string("unknown option ") + argv[i]);
  }
  std::unique_ptr<can::Transport> master, drivesEnd;
  auto take = [](auto&& r) -> std::unique_ptr<can::Transport> {
    if (auto* e = std::get_if<std::string>(&r)) die(*e);
    return std::move(std::get<0>(r));
  };
  if (transport == "udp") {
    master = take(can::UdpTransport::open({"127.0.0.1", 24300, "127.0.0.1", 24301}));
    drivesEnd = take(can::UdpTransport::open({"127.0.0.1", 24301, "127.0.0.1", 24300}));
  } else if (transport == "socketcan") {
    master = take(can::SocketCanTransport::open({interface, {}, false}));
    drivesEnd = take(can::SocketCanTransport::open({interface, {}, false}));
  } else {
    die("--transport must be udp or socketcan");
  }

  // The drives, stepped by hand on their own thread; the RPDO1 of drive 1 is watched for the
  // command under test before the drives see it.
  std::mutex mutex;
  sim::drives::EmulatedDrive left({.node = 1}), right({.node = 2});
  std::atomic<bool> stop{false};
  std::atomic<std::int32_t> awaited{0};
  std::atomic<rt::Nanos> commandedAt{0};
  std::vector<double> latency;
  std::thread drives([&] {
    sim::drives::FrameBuffer out;
    while (!stop.load()) {
      can::CanFrame f;
      const rt::Nanos now = rt::monotonicNow();
      out.clear();
      while (drivesEnd->receive(f, 0)) {
        if (const auto p = can::canopen::decodeRpdo1(f, 1);
            p && p->targetVelocity == awaited.load() && awaited.load() != 0) {
          latency.push_back(rt::toMillis(rt::monotonicNow() - commandedAt.load()));
          awaited.store(0);
        }
        left.onFrame(f, now, out);
        right.onFrame(f, now, out);
      }
      (void)left.poll(now, out);
      (void)right.poll(now, out);
      for (const auto& frame : out) (void)drivesEnd->send(frame);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the drives boot
  const can::canopen::NodeId nodes[] = {1, 2};
  if (const std::string e = can::configureDrives(*master, nodes); !e.empty()) die(e);

  app::MotorControlTask task(master.get(), can::BaseControllerOptions{});
  std::vector<double> taskJitter, peerJitter;
  std::thread control([&] { taskJitter = periodic(seconds, stop, [&](rt::Nanos now) { task.run({now, now}); }); });
  std::thread peer([&] { peerJitter = periodic(seconds, stop, [](rt::Nanos) {}); });
  // Commands: a new speed every ~100 ms at a varying phase. The two speeds differ by less than one
  // cycle's ramp step (0.7 m/s^2 * 10 ms), so the very next cycle's RPDO1 carries the new target.
  const can::DiffBase model({});
  for (int i = 0; i < 10; ++i) {  // enabled and ramped up to 0.05 m/s, the watchdog fed
    task.command({0.05, 0, rt::monotonicNow()});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const rt::Nanos end = rt::monotonicNow() + rt::fromSeconds(seconds - 1);
  for (int k = 1; rt::monotonicNow() < end; ++k) {
    const double v = k % 2 == 0 ? 0.05 : 0.0501;
    awaited.store(static_cast<std::int32_t>(std::lround(model.metresToCounts(v))));
    commandedAt.store(rt::monotonicNow());
    task.command({v, 0, rt::monotonicNow()});
    for (int i = 0; i < 2; ++i) {  // keep the watchdog fed until the next step
      std::this_thread::sleep_for(std::chrono::milliseconds(48 + k % 5));
      task.command({v, 0, rt::monotonicNow()});
    }
  }
  stop.store(true);
  control.join();
  peer.join();
  drives.join();
  const Stats tj = stats(taskJitter), pj = stats(peerJitter), lat = stats(latency);
  const bool emulated = transport == "socketcan";
  std::printf("transport %s%s, %.0f s\n", transport.c_str(), emulated ? " (in the hil VM: emulated time, TCG)" : "",
              seconds);
  std::printf(
      "jitter (start - release, ms)  motor_control p50 %.3f p99 %.3f max %.3f | bare loop p50 %.3f p99 %.3f max %.3f | "
      "p99 ratio %.2f\n",
      tj.p50, tj.p99, tj.max, pj.p50, pj.p99, pj.max, pj.p99 > 0 ? tj.p99 / pj.p99 : 0.0);
  std::printf(
      "command-to-wire latency (ms, %zu commands; includes the wait for the next 10 ms cycle): p50 %.2f p99 %.2f max "
      "%.2f\n",
      latency.size(), lat.p50, lat.p99, lat.max);
  if (latency.empty()) {
    app::MotorStatus st;
    (void)task.status(st);
    std::printf("no command reached the wire: base %s, drives %s / %s, %llu heartbeat losses, %llu frames received\n",
                can::toString(st.mode), can::cia402::toString(left.state()), can::cia402::toString(right.state()),
                static_cast<unsigned long long>(st.counters.heartbeatLosses),
                static_cast<unsigned long long>(st.bus.received));
    return 1;
  }
  return 0;
}
