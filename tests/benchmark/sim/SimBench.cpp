// explorb-bench-sim: the simulator's ray-cast sensors against their one-core budget (SPEC
// section 6): a Kinect 640x480 RGB-D frame with noise in at most 15 ms, a 720-beam lidar scan in
// at most 2 ms.
//
//   BM_Rgbd/{House,Bookstore,Procedural}   renderRgbd(), CameraModel::kinect() (noise on)
//   BM_Scan/{House,Bookstore,Procedural}   castScan(), LidarModel{} (noise on)
//
// Each iteration renders the next of a fixed set of poses spread over the world's free space
// (kPositions positions x kYaws headings, see freePoses()), so the figure is an average over
// views rather than one lucky view; the iteration counts are fixed whole sweeps over the poses.
// Time is manual (steady clock around the call), reported per frame in ms; counters: ms (mean),
// worst_pose_ms (the slowest pose's mean), Mrays_per_s, goal_ms and
// pass (1 when the mean is within the goal; the label says PASS/MISS too). Single-threaded: the
// sensors run on the calling thread and the Embree device has one thread (RayScene::build).
//
// The AWS worlds come from $EXPLORB_DATA_DIR/worlds, else the source tree's ../shared/data/worlds
// (as explorb-sim); without them their benchmarks are skipped with an error naming the path, and
// the procedural world still runs.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "sim_bridge/simulator/render/Sensors.hpp"
#include "sim_bridge/simulator/world/FreeSpace.hpp"
#include "sim_bridge/simulator/world/ProceduralWorld.hpp"
#include "sim_bridge/simulator/world/WorldLoader.hpp"

namespace {

using namespace explorb::sim;
using Clock = std::chrono::steady_clock;

constexpr int kPositions = 8;       // positions spread over the reachable free space
constexpr int kYaws = 4;            // headings at each position
constexpr int kClearanceCells = 4;  // 0.4 m at 0.1 m cells: the camera (0.2 m ahead) stays out of walls
constexpr double kRgbdGoalMs = 15.0;
constexpr double kScanGoalMs = 2.0;
constexpr std::uint32_t kProceduralSeed = 1;

// A world with its scene and poses. Heap-allocated and never moved: the scene points into the
// world's meshes.
struct Bench {
  World world;
  std::optional<RayScene> scene;
  std::vector<BasePose> poses;
};

std::string worldsDir() {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  return std::string(env != nullptr && *env != '\0' ? env : EXPLORB_DEFAULT_DATA_DIR) + "/worlds";
}

// True when every cell within kClearanceCells of (c, r) is reachable (so also free).
bool clear(const FreeSpaceGrid& g, const std::vector<std::uint8_t>& reach, int c, int r) {
  for (int dr = -kClearanceCells; dr <= kClearanceCells; ++dr) {
    for (int dc = -kClearanceCells; dc <= kClearanceCells; ++dc) {
      const int cc = c + dc, rr = r + dr;
      if (cc < 0 || rr < 0 || cc >= g.cols || rr >= g.rows) return false;
      if (reach[static_cast<std::size_t>(rr * g.cols + cc)] == 0) return false;
    }
  }
  return true;
}

// kPositions x kYaws poses: cells reachable from the start (0, 0) at the robot's heights, inside
// the walls' footprint and kClearanceCells clear of anything, taken at even strides through the
// row-major list (so they spread over the rooms), at headings offset from the axes.
std::vector<BasePose> freePoses(const World& w) {
  const FreeSpaceGrid g = rasteriseCollision(w, {0.05F, 0.13F, 0.3F, 0.5F}, 0.1F);
  const std::vector<std::uint8_t> reach = g.reachableFrom(0.0F, 0.0F);
  std::vector<BasePose> cells;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const float x = g.originX + (static_cast<float>(c) + 0.5F) * g.resolution;
      const float y = g.originY + (static_cast<float>(r) + 0.5F) * g.resolution;
      const bool inside = x > w.minX && x < w.maxX && y > w.minY && y < w.maxY;
      if (inside && clear(g, reach, c, r)) cells.push_back({x, y, 0});
    }
  }
  std::vector<BasePose> poses;
  if (cells.empty()) return poses;
  for (int i = 0; i < kPositions; ++i) {
    const BasePose at = cells[(cells.size() * static_cast<std::size_t>(2 * i + 1)) / (2 * kPositions)];
    for (int k = 0; k < kYaws; ++k) poses.push_back({at.x, at.y, 0.3 + 2 * M_PI * k / kYaws});
  }
  return poses;
}

// Loads (once per process) "house", "bookstore" or "procedural"; nullptr after SkipWithError.
const Bench* benchFor(const std::string& name, benchmark::State& state) {
  static std::map<std::string, std::unique_ptr<Bench>> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second.get();
  auto b = std::make_unique<Bench>();
  if (name == "procedural") {
    b->world = proceduralWorld(kProceduralSeed);
  } else {
    const std::string dir = worldsDir(), file = worldFilePath(name, dir);
    if (!std::filesystem::exists(file)) {
      state.SkipWithError(
          ("AWS worlds missing: no " + file + " (set EXPLORB_DATA_DIR to the folder holding worlds/)").c_str());
      return nullptr;
    }
    WorldLoadOptions options;
    options.dataDir = dir;
    auto loaded = loadWorld(name, options);
    if (auto* e = std::get_if<std::string>(&loaded)) {
      state.SkipWithError(("cannot load " + name + ": " + *e).c_str());
      return nullptr;
    }
    b->world = std::move(std::get<World>(loaded));
  }
  auto built = RayScene::build(b->world);
  if (auto* e = std::get_if<std::string>(&built)) {
    state.SkipWithError(e->c_str());
    return nullptr;
  }
  b->scene.emplace(std::move(std::get<RayScene>(built)));
  b->poses = freePoses(b->world);
  if (b->poses.empty()) {
    state.SkipWithError(("no free poses found in " + name).c_str());
    return nullptr;
  }
  return (cache[name] = std::move(b)).get();
}

// Times `call(pose)` per iteration over the poses in turn and reports against `goalMs`.
// worst_pose_ms is the slowest pose's mean (less sensitive to a preempted frame than a maximum).
template <typename Call>
void timePoses(benchmark::State& state, const Bench& b, double raysPerCall, double goalMs, Call&& call) {
  std::vector<double> perPose(b.poses.size(), 0.0);
  std::vector<int> perPoseCalls(b.poses.size(), 0);
  std::size_t next = 0;
  double total = 0;
  for (auto _ : state) {
    const std::size_t i = next++ % b.poses.size();
    const auto t0 = Clock::now();
    call(b.poses[i]);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(s);
    total += s;
    perPose[i] += s;
    ++perPoseCalls[i];
  }
  const double calls = static_cast<double>(state.iterations());
  if (calls == 0 || total <= 0) return;
  double worstPose = 0;
  for (std::size_t i = 0; i < perPose.size(); ++i) {
    if (perPoseCalls[i] > 0) worstPose = std::max(worstPose, perPose[i] / perPoseCalls[i]);
  }
  const double ms = 1e3 * total / calls;
  state.counters["ms"] = ms;
  state.counters["worst_pose_ms"] = 1e3 * worstPose;
  state.counters["Mrays_per_s"] = raysPerCall * calls / total / 1e6;
  state.counters["goal_ms"] = goalMs;
  state.counters["pass"] = ms <= goalMs ? 1 : 0;
  char label[64];
  std::snprintf(label, sizeof label, "%s (goal %.0f ms, %zu poses)", ms <= goalMs ? "PASS" : "MISS", goalMs,
                b.poses.size());
  state.SetLabel(label);
}

void BM_Rgbd(benchmark::State& state, const char* world) {
  const Bench* b = benchFor(world, state);
  if (b == nullptr) return;
  const CameraModel cam = CameraModel::kinect();
  std::mt19937_64 rng(1);
  RgbdImage img;
  timePoses(state, *b, static_cast<double>(cam.width) * cam.height, kRgbdGoalMs, [&](const BasePose& pose) {
    renderRgbd(*b->scene, b->world, cam, pose, rng, img);
    benchmark::DoNotOptimize(img.depth.data);
  });
}

void BM_Scan(benchmark::State& state, const char* world) {
  const Bench* b = benchFor(world, state);
  if (b == nullptr) return;
  const LidarModel lidar;
  std::mt19937_64 rng(1);
  std::vector<float> ranges;
  timePoses(state, *b, lidar.beams, kScanGoalMs, [&](const BasePose& pose) {
    castScan(*b->scene, lidar, pose, rng, ranges);
    benchmark::DoNotOptimize(ranges.data());
  });
}

// Loading an AWS world from its SDF, meshes and textures (the simulator's start-up); not cached.
void BM_WorldLoad(benchmark::State& state, const char* world) {
  const std::string dir = worldsDir(), file = worldFilePath(world, dir);
  if (!std::filesystem::exists(file)) {
    state.SkipWithError(
        ("AWS worlds missing: no " + file + " (set EXPLORB_DATA_DIR to the folder holding worlds/)").c_str());
    return;
  }
  WorldLoadOptions options;
  options.dataDir = dir;
  for (auto _ : state) {
    auto loaded = loadWorld(world, options);
    if (auto* e = std::get_if<std::string>(&loaded)) {
      state.SkipWithError(("cannot load " + std::string(world) + ": " + *e).c_str());
      return;
    }
    benchmark::DoNotOptimize(loaded);
  }
}
BENCHMARK_CAPTURE(BM_WorldLoad, House, "house")->Unit(benchmark::kSecond)->Iterations(2);
BENCHMARK_CAPTURE(BM_WorldLoad, Bookstore, "bookstore")->Unit(benchmark::kSecond)->Iterations(2);

// Fixed iteration counts, whole sweeps over the poses, so every pose weighs the same (a time-based
// count would stop part-way through the list): 2 sweeps of frames, 100 of scans.
constexpr int kPoses = kPositions * kYaws;
#define EXPLORB_SIM_BENCH(fn, name, world, sweeps) \
  BENCHMARK_CAPTURE(fn, name, world)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations((sweeps)*kPoses)
EXPLORB_SIM_BENCH(BM_Rgbd, House, "house", 2);
EXPLORB_SIM_BENCH(BM_Rgbd, Bookstore, "bookstore", 2);
EXPLORB_SIM_BENCH(BM_Rgbd, Procedural, "procedural", 2);
EXPLORB_SIM_BENCH(BM_Scan, House, "house", 100);
EXPLORB_SIM_BENCH(BM_Scan, Bookstore, "bookstore", 100);
EXPLORB_SIM_BENCH(BM_Scan, Procedural, "procedural", 100);

}  // namespace

BENCHMARK_MAIN();
