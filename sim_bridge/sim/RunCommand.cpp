// explorb-sim run: the world live over DDS. Simulation time advances event by event; each event
// is released at wall time start + t / rtf + lag (or at once with --rtf 0), so a slow machine runs
// the same simulation slower and the robot, which follows rt/clock, never notices. When rendering
// cannot keep the pace, the lag grows instead of frames being skipped, and the run never races to
// catch up (a burst would overrun the robot's keep-last-1 readers); the printed rtf is the one achieved.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "sim_bridge/motion/PathFollower.hpp"
#include "sim_bridge/sim/CanWheels.hpp"
#include "sim_bridge/sim/Commands.hpp"
#include "sim_bridge/sim/DdsBridge.hpp"
#include "sim_bridge/sim/Waypoints.hpp"

namespace explorb::sim {
namespace {

std::atomic<bool> gStop{false};
extern "C" void onSignal(int) { gStop.store(true); }

using WallClock = std::chrono::steady_clock;

double secondsSince(WallClock::time_point t0) {
  return std::chrono::duration<double>(WallClock::now() - t0).count();
}

void printProgress(const Simulation& sim, const DdsBridge& bridge, double wallS, const char* what) {
  const DriveState& d = sim.drive();
  const BridgeCounters& c = bridge.counters();
  const double simS = rt::toSeconds(sim.now());
  std::printf("%s sim %.1f s, wall %.1f s (rtf %.2f), pose (%.2f, %.2f, %.2f rad), frames %llu, scans %llu, "
              "cmd_vel %llu (rejected %llu), bumps %llu\n",
              what, simS, wallS, wallS > 0 ? simS / wallS : 0.0, d.pose.x, d.pose.y, d.pose.yaw,
              static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.scans),
              static_cast<unsigned long long>(c.commands), static_cast<unsigned long long>(c.rejectedCommands),
              static_cast<unsigned long long>(sim.bumps()));
  std::fflush(stdout);
}

}  // namespace

int runCommand(const SimOptions& o, const LoadedWorld& world) {
  auto created = DdsBridge::create(o.domain);
  if (auto* s = std::get_if<dds::Status>(&created)) {
    std::fprintf(stderr, "explorb-sim: DDS: %s\n", s->message().c_str());
    return 1;
  }
  DdsBridge& bridge = *std::get<std::unique_ptr<DdsBridge>>(created);
  Simulation sim(world.world, *world.scene, *world.collider, o.sim);
  std::unique_ptr<CanWheels> wheels;
  if (o.canLocalPort != 0) {
    auto opened = CanWheels::open({"0.0.0.0", o.canLocalPort, o.canHost, o.canRemotePort}, o.sim.limits);
    if (auto* e = std::get_if<std::string>(&opened)) {
      std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
      return 1;
    }
    wheels = std::move(std::get<std::unique_ptr<CanWheels>>(opened));
    std::printf("wheels: CANopen drives 1 and 2 on UDP port %u <-> %s:%u (rt/cmd_vel ignored)\n", o.canLocalPort,
                o.canHost.c_str(), o.canRemotePort);
  }
  std::unique_ptr<PathFollower> script;  // --path: the base follows the planned route
  if (!o.path.empty()) {
    const PathPlanner planner(rasteriseCollision(world.world, {0.05F, 0.15F, 0.25F, 0.35F, 0.45F}, 0.05F),
                              PlannerOptions{o.sim.limits.footprintRadius});
    auto planned = scriptedRoute(o.path, o.sim.start, planner);
    if (auto* e = std::get_if<std::string>(&planned)) {
      std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
      return 1;
    }
    script = std::make_unique<PathFollower>(std::get<std::vector<Point2>>(planned),
                                            FollowerOptions{o.sim.limits.maxLinear, o.sim.limits.maxAngular});
    std::printf("base: scripted along the route of %s (rt/cmd_vel ignored)\n", o.path.c_str());
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::printf("running on DDS domain %u at real-time factor %.2f%s\n", o.domain, o.realTimeFactor,
              o.realTimeFactor == 0 ? " (as fast as possible)" : "");
  std::fflush(stdout);

  const rt::Nanos end = o.durationS > 0 ? rt::fromSeconds(o.durationS) : rt::kNever;
  const rt::Nanos cmdTimeout = rt::fromSeconds(o.cmdTimeoutS);
  rt::Nanos lastCommandAt = -cmdTimeout;  // no command yet: stopped
  rt::Nanos nextInfo = 0, nextProgress = 5 * rt::kNanosPerSecond;
  const auto wallStart = WallClock::now();
  double lagS = 0;
  while (!gStop.load() && sim.now() < end) {
    const Due due = sim.advance();
    // Until this event's wall time comes, take velocity commands as they arrive.
    for (;;) {
      double aheadS = 0;
      if (o.realTimeFactor > 0) {
        aheadS = rt::toSeconds(sim.now()) / o.realTimeFactor + lagS - secondsSince(wallStart);
        if (aheadS < 0) lagS -= aheadS;  // late: shift the schedule rather than catch up
      }
      // With CAN wheels the drives answer the bus at least every millisecond while we wait.
      auto timeout = static_cast<dds_duration_t>(aheadS * 1e9);
      if (wheels) timeout = std::min<dds_duration_t>(timeout, DDS_MSECS(1));
      if (auto cmd = bridge.takeCommand(timeout > 0 ? timeout : 0); cmd && !wheels && !script) {
        sim.command(cmd->v, cmd->w);
        lastCommandAt = sim.now();
      }
      if (wheels) wheels->step(sim.now() - rt::fromSeconds(std::max(0.0, aheadS) * o.realTimeFactor));
      if (timeout <= 0 || gStop.load()) break;
    }
    if (wheels) {
      double v = 0, w = 0;
      wheels->velocity(v, w);
      sim.command(v, w);
    } else if (script) {
      if (due.clock) {
        const VelocityCmd cmd = script->done() ? VelocityCmd{} : script->update(sim.drive().pose);
        sim.command(cmd.v, cmd.w);
      }
    } else if (sim.now() - lastCommandAt > cmdTimeout) {
      sim.command(0, 0);  // the robot went quiet: stop the base
    }
    if (due.clock) bridge.publishClock(sim.now());
    if (sim.now() >= nextInfo) {
      bridge.publishCameraInfo(o.sim.camera, sim.now());
      nextInfo += rt::kNanosPerSecond;
    }
    if (due.camera) bridge.publishFrame(sim.renderCamera(), sim.drive().pose, sim.now());
    if (due.scan) bridge.publishScan(o.sim.lidar, o.sim.scanHz, sim.castLidar(), sim.now());
    if (sim.now() >= nextProgress) {
      printProgress(sim, bridge, secondsSince(wallStart), "progress:");
      nextProgress += 5 * rt::kNanosPerSecond;
    }
  }
  printProgress(sim, bridge, secondsSince(wallStart), gStop.load() ? "stopped by signal:" : "finished:");
  if (bridge.counters().writeErrors > 0) {
    std::fprintf(stderr, "explorb-sim: %llu DDS writes failed\n", static_cast<unsigned long long>(bridge.counters().writeErrors));
    return 1;
  }
  return 0;
}

}  // namespace explorb::sim
