// explorb-sim run: the world live over DDS. Simulation time advances event by event; each event
// is released at wall time start + t / rtf + lag (or at once with --rtf 0), so a slow machine runs
// the same simulation slower and the robot, which follows rt/clock, never notices. When rendering
// cannot keep the pace, the lag grows instead of frames being skipped, and the run never races to
// catch up (a burst would overrun the robot's keep-last-1 readers); the printed rtf is the one achieved.
//
// The run ends on a signal, at --duration, at the end of the --path route, or (--can-udp) when the
// robot went away: once the master was heard, 0.5 s of wall time without a CAN frame from it. That
// silence is counted from the first rt/clock tick published after its last frame, so a stall of the
// simulation itself (a long render, during which a master on rt/clock has nothing to answer) is not
// taken for a lost robot. With --run-dir the simulator's part of the run folder is written
// (SimRunFolder.hpp): ground_truth.tum during the run, sim.json at the end, whatever ended it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>

#include "drivers/formats/AtomicFile.hpp"
#include "sim_bridge/simulator/motion/PathFollower.hpp"
#include "sim_bridge/simulator/app/CanWheels.hpp"
#include "sim_bridge/simulator/app/Commands.hpp"
#include "sim_bridge/simulator/app/DdsBridge.hpp"
#include "sim_bridge/simulator/app/SimRunFolder.hpp"
#include "sim_bridge/simulator/app/Waypoints.hpp"

namespace explorb::sim {
namespace {

std::atomic<bool> gStop{false};
extern "C" void onSignal(int) { gStop.store(true); }

using WallClock = std::chrono::steady_clock;
constexpr auto kRobotLostAfter = std::chrono::milliseconds(500);  // wall time without a CAN frame
constexpr double kAfterLossS = 1.0;  // sim seconds the world runs on after the robot was lost

double secondsSince(WallClock::time_point t0) { return std::chrono::duration<double>(WallClock::now() - t0).count(); }

// Robot loss over CAN (see the header): fed with the wheels' last frame and the clock ticks.
class MasterWatch {
 public:
  void onTick(WallClock::time_point now) noexcept {
    if (!awaitingTick_) return;
    awaitingTick_ = false;
    counting_ = true;
    silentFrom_ = now;
  }
  [[nodiscard]] bool lost(std::optional<WallClock::time_point> lastHeard, WallClock::time_point now) noexcept {
    if (!lastHeard) return false;  // never heard: no master yet, nothing to lose
    if (!everHeard_ || *lastHeard != heard_) {
      everHeard_ = true;
      heard_ = *lastHeard;
      awaitingTick_ = true;
      counting_ = false;
    }
    return counting_ && now - silentFrom_ > kRobotLostAfter;
  }

 private:
  // Plain members rather than optionals: GCC 12 warns of maybe-uninitialised optional time points.
  WallClock::time_point heard_{}, silentFrom_{};
  bool everHeard_{false};
  bool awaitingTick_{false};  // a frame came: the silence starts at the next tick
  bool counting_{false};      // silentFrom_ holds that tick
};

// One run: the event loop and what it keeps for the summary.
class LiveRun {
 public:
  LiveRun(const SimOptions& o, Simulation& sim, DdsBridge& bridge, CanWheels* wheels, PathFollower* script,
          SimRunFolder* folder)
      : o_(o),
        sim_(sim),
        bridge_(bridge),
        wheels_(wheels),
        script_(script),
        folder_(folder),
        cmdTimeout_(rt::fromSeconds(o.cmdTimeoutS)),
        lastCommandAt_(-cmdTimeout_) {}  // no command yet: stopped

  EndReason run() {
    const rt::Nanos end = o_.durationS > 0 ? rt::fromSeconds(o_.durationS) : rt::kNever;
    while (!gStop.load() && sim_.now() < end && !routeDone_) {
      const BasePose before = sim_.drive().pose;
      const Due due = sim_.advance();
      distanceM_ += std::hypot(sim_.drive().pose.x - before.x, sim_.drive().pose.y - before.y);
      if (!serveUntilDue()) {
        lostAtS_ = rt::toSeconds(sim_.now());
        std::fprintf(stderr, "robot lost: no CAN traffic from the master for 0.5 s at sim t=%.3f s\n", *lostAtS_);
      }
      // After the loss the world runs on for kAfterLossS, so the run folder shows the drives'
      // own watchdog stopping the wheels (250 ms after the master's last frame).
      if (lostAtS_ && rt::toSeconds(sim_.now()) >= *lostAtS_ + kAfterLossS) return EndReason::RobotLost;
      commandBase(due);
      publish(due);
    }
    if (routeDone_) return EndReason::RouteDone;
    return gStop.load() ? EndReason::Signal : EndReason::Duration;
  }

  [[nodiscard]] double distanceM() const noexcept { return distanceM_; }
  [[nodiscard]] std::optional<double> lostAtS() const noexcept { return lostAtS_; }
  [[nodiscard]] std::optional<double> stoppedAfterPauseS() const noexcept { return stoppedAfterPauseS_; }
  [[nodiscard]] bool movingAtPause() const noexcept { return movingAtPause_; }
  [[nodiscard]] WallClock::time_point wallStart() const noexcept { return wallStart_; }

  void printProgress(const char* what) const {
    const DriveState& d = sim_.drive();
    const BridgeCounters& c = bridge_.counters();
    const double simS = rt::toSeconds(sim_.now()), wallS = secondsSince(wallStart_);
    std::printf(
        "%s sim %.1f s, wall %.1f s (rtf %.2f), pose (%.2f, %.2f, %.2f rad), frames %llu, scans %llu, "
        "cmd_vel %llu (rejected %llu), bumps %llu\n",
        what, simS, wallS, wallS > 0 ? simS / wallS : 0.0, d.pose.x, d.pose.y, d.pose.yaw,
        static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.scans),
        static_cast<unsigned long long>(c.commands), static_cast<unsigned long long>(c.rejectedCommands),
        static_cast<unsigned long long>(sim_.bumps()));
    std::fflush(stdout);
  }

 private:
  // Until the current event's wall time comes, takes velocity commands as they arrive (with CAN
  // wheels the drives answer the bus at least every millisecond). False when the robot was lost.
  bool serveUntilDue() {
    for (;;) {
      double aheadS = 0;
      if (o_.realTimeFactor > 0) {
        aheadS = rt::toSeconds(sim_.now()) / o_.realTimeFactor + lagS_ - secondsSince(wallStart_);
        if (aheadS < 0) lagS_ -= aheadS;  // late: shift the schedule rather than catch up
      }
      auto timeout = static_cast<dds_duration_t>(aheadS * 1e9);
      if (wheels_) timeout = std::min<dds_duration_t>(timeout, DDS_MSECS(1));
      if (auto cmd = bridge_.takeCommand(timeout > 0 ? timeout : 0); cmd && !wheels_ && !script_) {
        sim_.command(cmd->v, cmd->w);
        lastCommandAt_ = sim_.now();
      }
      if (wheels_) {
        wheels_->step(sim_.now() - rt::fromSeconds(std::max(0.0, aheadS) * o_.realTimeFactor));
        if (!lostAtS_ && watch_.lost(wheels_->lastHeard(), WallClock::now())) return false;
      }
      if (timeout <= 0 || gStop.load()) return true;
    }
  }

  void commandBase(const Due& due) {
    if (wheels_) {
      double left = 0, right = 0;
      wheels_->travel(left, right);
      sim_.roll(left, right);
    } else if (script_) {
      if (due.clock) {
        const VelocityCmd cmd = script_->done() ? VelocityCmd{} : script_->update(sim_.drive().pose);
        sim_.command(cmd.v, cmd.w);
      }
      const DriveState& d = sim_.drive();
      routeDone_ = script_->done() && std::abs(d.v) < 1e-3 && std::abs(d.w) < 1e-3;  // stopped at the end
    } else if (sim_.now() - lastCommandAt_ > cmdTimeout_) {
      sim_.command(0, 0);  // the robot went quiet: stop the base
    }
  }

  void publish(const Due& due) {
    if (due.clock) {
      bridge_.publishClock(sim_.now());
      watch_.onTick(WallClock::now());
    }
    if (sim_.now() >= nextInfo_) {
      bridge_.publishCameraInfo(o_.sim.camera, sim_.now());
      nextInfo_ += rt::kNanosPerSecond;
    }
    const rt::Nanos now = sim_.now();
    const bool paused = o_.pauseSensorsForS > 0 && now >= rt::fromSeconds(o_.pauseSensorsAtS) &&
                        now < rt::fromSeconds(o_.pauseSensorsAtS + o_.pauseSensorsForS);
    if (due.camera) {
      if (!paused) bridge_.publishFrame(sim_.renderCamera(), sim_.drive().pose, now);
      if (folder_) folder_->addPose(now, sim_.drive().pose);
    }
    if (due.scan && !paused) bridge_.publishScan(o_.sim.lidar, o_.sim.scanHz, sim_.castLidar(), now);
    if (!paused && (due.camera || due.scan)) lastSampleAt_ = now;
    framed_ = framed_ || (due.camera && !paused) || o_.sim.cameraHz == 0;
    scanned_ = scanned_ || (due.scan && !paused) || o_.sim.scanHz == 0;
    if (!o_.readyFile.empty() && !ready_ && framed_ && scanned_) {
      ready_ = true;
      if (const std::string e = formats::writeFileAtomically(o_.readyFile, "ready\n"); !e.empty()) {
        std::fprintf(stderr, "explorb-sim: --ready: %s\n", e.c_str());
      }
    }
    // The robot must stop within 200 ms of the last frame or scan (SPEC section 8): when its drives
    // were both commanded to zero, after the last sample before the pause.
    if (paused && wheels_ != nullptr && !pauseSeen_) {
      pauseSeen_ = true;
      movingAtPause_ = !wheels_->targetsZero();
    }
    if (paused && wheels_ != nullptr && !stoppedAfterPauseS_ && wheels_->targetsZero()) {
      stoppedAfterPauseS_ = rt::toSeconds(now - lastSampleAt_);
    }
    if (sim_.now() >= nextProgress_) {
      printProgress("progress:");
      nextProgress_ += 5 * rt::kNanosPerSecond;
    }
  }

  const SimOptions& o_;
  Simulation& sim_;
  DdsBridge& bridge_;
  CanWheels* wheels_;
  PathFollower* script_;
  SimRunFolder* folder_;
  MasterWatch watch_;
  const rt::Nanos cmdTimeout_;
  rt::Nanos lastCommandAt_;
  rt::Nanos nextInfo_{0}, nextProgress_{5 * rt::kNanosPerSecond};
  const WallClock::time_point wallStart_{WallClock::now()};
  double lagS_{0}, distanceM_{0};
  bool routeDone_{false};
  std::optional<double> lostAtS_;
  rt::Nanos lastSampleAt_{0};                           // the newest camera frame or scan published
  std::optional<double> stoppedAfterPauseS_;            // --pause-sensors: its drives zero this long after it
  bool pauseSeen_{false}, movingAtPause_{false};        // the drives' targets not zero when the pause began
  bool framed_{false}, scanned_{false}, ready_{false};  // --ready: the first frame and scan, the file
};

std::variant<std::unique_ptr<PathFollower>, std::string> openScript(const SimOptions& o, const LoadedWorld& world) {
  const PathPlanner planner = scriptPlanner(world.world, o.sim.limits.footprintRadius);
  auto planned = scriptedRoute(o.path, o.sim.start, planner);
  if (auto* e = std::get_if<std::string>(&planned)) return *e;
  return std::make_unique<PathFollower>(std::get<std::vector<Point2>>(planned),
                                        FollowerOptions{o.sim.limits.maxLinear, o.sim.limits.maxAngular});
}

}  // namespace

int runCommand(const SimOptions& o, const LoadedWorld& world) {
  // Handlers first: a signal from here on ends the run through the loop, and the run folder is finished.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  auto created = DdsBridge::create(o.domain);
  if (auto* s = std::get_if<dds::Status>(&created)) {
    std::fprintf(stderr, "explorb-sim: DDS: %s\n", s->message().c_str());
    return 1;
  }
  DdsBridge& bridge = *std::get<std::unique_ptr<DdsBridge>>(created);
  Simulation sim(world.world, *world.scene, *world.collider, o.sim);
  std::unique_ptr<CanWheels> wheels;
  if (o.canLocalPort != 0) {
    auto opened = CanWheels::open({o.canBind, o.canLocalPort, o.canHost, o.canRemotePort}, o.sim.limits);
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
    auto opened = openScript(o, world);
    if (auto* e = std::get_if<std::string>(&opened)) {
      std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
      return 1;
    }
    script = std::move(std::get<std::unique_ptr<PathFollower>>(opened));
    std::printf("base: scripted along the route of %s (rt/cmd_vel ignored)\n", o.path.c_str());
  }
  std::unique_ptr<SimRunFolder> folder;
  if (!o.runDir.empty()) {
    auto opened = SimRunFolder::open(o.runDir);
    if (auto* e = std::get_if<std::string>(&opened)) {
      std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
      return 1;
    }
    folder = std::move(std::get<std::unique_ptr<SimRunFolder>>(opened));
  }
  std::printf("running on DDS domain %u at real-time factor %.2f%s\n", o.domain, o.realTimeFactor,
              o.realTimeFactor == 0 ? " (as fast as possible)" : "");
  std::fflush(stdout);

  LiveRun run(o, sim, bridge, wheels.get(), script.get(), folder.get());
  const EndReason end = run.run();
  const double wallS = secondsSince(run.wallStart());
  run.printProgress(end == EndReason::Signal      ? "stopped by signal:"
                    : end == EndReason::RouteDone ? "route done:"
                    : end == EndReason::RobotLost ? "robot lost:"
                                                  : "finished:");
  if (wheels) {
    const auto& c = wheels->counters();
    std::printf("wheels: %llu CAN frames in, %llu out (%llu dropped), %llu communication-loss stops\n",
                static_cast<unsigned long long>(c.framesIn), static_cast<unsigned long long>(c.framesOut),
                static_cast<unsigned long long>(c.sendDropped),
                static_cast<unsigned long long>(wheels->commLossStops()));
  }
  int rc = end == EndReason::RobotLost ? 3 : 0;
  if (folder) {
    const BridgeCounters& c = bridge.counters();
    const bool paused = o.pauseSensorsForS > 0;
    const RunSummary summary{.world = world.world.name,
                             .simS = rt::toSeconds(sim.now()),
                             .wallS = wallS,
                             .rtfRequested = o.realTimeFactor,
                             .collisions = sim.bumps(),
                             .frames = c.frames,
                             .scans = c.scans,
                             .distanceM = run.distanceM(),
                             .end = end,
                             .robotLostAtS = run.lostAtS(),
                             .sensorPauseAtS = paused ? std::optional(o.pauseSensorsAtS) : std::nullopt,
                             .sensorPauseForS = paused ? std::optional(o.pauseSensorsForS) : std::nullopt,
                             .stoppedAfterPauseS = run.stoppedAfterPauseS(),
                             .movingAtPause = run.movingAtPause()};
    if (std::string e = folder->finish(summary); !e.empty()) {
      std::fprintf(stderr, "explorb-sim: run folder: %s\n", e.c_str());
      rc = 1;
    } else {
      std::printf("run folder: %s (ground_truth.tum, sim.json; end: %s)\n", folder->dir().c_str(), nameOf(end));
    }
  }
  std::fflush(stdout);
  if (bridge.counters().writeErrors > 0) {
    std::fprintf(stderr, "explorb-sim: %llu DDS writes failed\n",
                 static_cast<unsigned long long>(bridge.counters().writeErrors));
    rc = 1;
  }
  return rc;
}

}  // namespace explorb::sim
