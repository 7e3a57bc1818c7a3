// explorb-sim drive: a scripted drive through waypoints along planned collision-free paths,
// recorded as a TUM RGB-D dataset with exact ground truth. Runs as fast as the renderer allows;
// the result depends only on the world, the waypoints, the settings and the seed.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "drivers/formats/AtomicFile.hpp"
#include "sim_bridge/simulator/motion/PathFollower.hpp"
#include "sim_bridge/simulator/app/Commands.hpp"
#include "sim_bridge/simulator/app/TumRecorder.hpp"
#include "sim_bridge/simulator/app/Waypoints.hpp"

namespace explorb::sim {
namespace {

constexpr double kStuckAfterS = 20;  // sim seconds without getting closer to the goal

}  // namespace

// The waypoints only (not the planned legs: the robot plans its own), written through FILE.part.
int routeCommand(const SimOptions& o, const LoadedWorld& world) {
  std::vector<Point2> waypoints;
  if (o.path.empty()) {
    waypoints = figureEight(o.sim.start, scriptPlanner(world.world, o.sim.limits.footprintRadius));
    if (waypoints.empty()) {
      std::fprintf(stderr, "explorb-sim: no figure-eight fits around the start (%.2f, %.2f)\n", o.sim.start.x,
                   o.sim.start.y);
      return 1;
    }
  } else {
    auto loaded = loadWaypoints(o.path);
    if (auto* e = std::get_if<std::string>(&loaded)) {
      std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
      return 1;
    }
    waypoints = std::get<std::vector<Point2>>(loaded);
  }
  std::string text = "# waypoints (x y, m, map = world frame) from explorb-sim route\n";
  char line[64];
  for (const Point2& p : waypoints) {
    std::snprintf(line, sizeof line, "%.3f %.3f\n", p.x, p.y);
    text += line;
  }
  if (std::string e = formats::writeFileAtomically(o.out, text); !e.empty()) {
    std::fprintf(stderr, "explorb-sim: %s\n", e.c_str());
    return 1;
  }
  std::printf("%zu waypoints written to %s\n", waypoints.size(), o.out.c_str());
  return 0;
}

int driveCommand(const SimOptions& o, const LoadedWorld& world) {
  const auto wallStart = std::chrono::steady_clock::now();
  SimSettings settings = o.sim;
  settings.scanHz = 0;     // the dataset is the camera's
  settings.clockHz = 100;  // the path follower's rate
  const PathPlanner planner = scriptPlanner(world.world, settings.limits.footprintRadius);
  const BasePose& start = settings.start;
  auto planned = scriptedRoute(o.path, start, planner);
  if (auto* e = std::get_if<std::string>(&planned)) {
    std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
    return 1;
  }
  const std::vector<Point2>& route = std::get<std::vector<Point2>>(planned);

  auto opened = TumRecorder::open(o.out, settings.camera);
  if (auto* e = std::get_if<std::string>(&opened)) {
    std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
    return 1;
  }
  TumRecorder& recorder = *std::get<std::unique_ptr<TumRecorder>>(opened);
  Simulation sim(world.world, *world.scene, *world.collider, settings);
  PathFollower follower(route, FollowerOptions{settings.limits.maxLinear, settings.limits.maxAngular});
  const rt::Nanos end = o.durationS > 0 ? rt::fromSeconds(o.durationS) : rt::kNever;
  double best = routeLength(route);
  rt::Nanos bestAt = 0, nextProgress = 10 * rt::kNanosPerSecond;
  double travelled = 0;
  BasePose last = start;
  while (!follower.done() && sim.now() < end) {
    const Due due = sim.advance();
    const BasePose& pose = sim.drive().pose;
    travelled += std::hypot(pose.x - last.x, pose.y - last.y);
    last = pose;
    if (due.clock) {
      const VelocityCmd cmd = follower.update(pose);
      sim.command(cmd.v, cmd.w);
      if (follower.remaining() < best - 0.05) {
        best = follower.remaining();
        bestAt = sim.now();
      } else if (rt::toSeconds(sim.now() - bestAt) > kStuckAfterS) {
        std::fprintf(stderr,
                     "explorb-sim: stuck at (%.2f, %.2f) for %.0f s with %.1f m to go (bumps %llu); nothing written\n",
                     pose.x, pose.y, kStuckAfterS, follower.remaining(), static_cast<unsigned long long>(sim.bumps()));
        return 1;
      }
    }
    if (due.camera && !recorder.add(sim.now(), sim.renderCamera(), pose)) break;
    if (sim.now() >= nextProgress) {
      std::printf("progress: sim %.0f s, %zu frames, %.1f m to go\n", rt::toSeconds(sim.now()), recorder.frames(),
                  follower.remaining());
      std::fflush(stdout);
      nextProgress += 10 * rt::kNanosPerSecond;
    }
  }
  if (const std::string e = recorder.finish(); !e.empty()) {
    std::fprintf(stderr, "explorb-sim: %s\n", e.c_str());
    return 1;
  }
  const double wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  std::printf("drove %.1f m in %.1f sim s (%s), %zu frames at %.0f Hz, bumps %llu: %s (wall %.1f s)\n", travelled,
              rt::toSeconds(sim.now()), follower.done() ? "route complete" : "--duration reached", recorder.frames(),
              settings.cameraHz, static_cast<unsigned long long>(sim.bumps()), o.out.c_str(), wallS);
  return 0;
}

}  // namespace explorb::sim
