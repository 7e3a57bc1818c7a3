// explorb-bench-slam: the SLAM front end's budgets (issue 6) on a TUM RGB-D folder, on one core
// (a timed tool, like explorb-bench-can):
//   1. tracking per frame: ORB extraction + Frame construction (buildFrame) and Tracker::track,
//      timed apart and together (goal: median <= 15 ms, p99 <= 33 ms for the sum);
//   2. local bundle adjustment per keyframe (goal: <= 300 ms), timed apart from tracking;
//   3. the peer: OpenCV's cv::ORB on the same frames for the ORB part (ratio of medians);
//   4. memory after N keyframes, and what map_snapshot and the global BA cost on that map
//      (SlamBenchMemory.cpp; the global BA against itself in one unsliced run);
//   5. heap allocations per frame after 30 warm-up frames (goal: none), with the counter of
//      tests/support/AllocCounter (C++ operator new on this thread).
//   explorb-bench-slam [--tum DIR] [--frames N] [--keyframes N]
// DIR defaults to $EXPLORB_DATA_DIR/rgbd/7scenes-50, else the source tree's
// ../shared/data/rgbd/7scenes-50. The process is pinned to one CPU and OpenCV
// run one thread. Goals missed still exit 0; bad arguments exit 2; unreadable data exits 1.
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <variant>

#include "drivers/formats/Tum.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/slam/tracking/Tracker.hpp"
#include "tests/benchmark/slam/SlamBench.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/support/PinCpu.hpp"

namespace explorb::bench {

using namespace explorb::slam;
namespace tum = explorb::formats::tum;
using Clock = std::chrono::steady_clock;

void row(const char* name, const Stats& s, const char* goal, const char* verdict) {
  std::printf("  %-40s %9.2f %9.2f %9.2f   %-14s %s\n", name, s.p50, s.p99, s.max, goal, verdict);
}

void note(const std::string& text) { std::printf("    %s\n", text.c_str()); }

namespace {

constexpr double kMedianGoalMs = 15, kP99GoalMs = 33, kBaGoalMs = 300;
constexpr int kWarmUpFrames = 30;
constexpr std::size_t kMinSamples = 200;  // short sequences are run several times (fresh state each run)

const char* kUsage =
    "usage: explorb-bench-slam [--tum DIR] [--frames N] [--keyframes N]\n"
    "  --tum: a TUM RGB-D folder (default $EXPLORB_DATA_DIR/rgbd/7scenes-50, else the source tree's\n"
    "  ../shared/data/rgbd/7scenes-50); --frames: the first N frames only (default all); --keyframes:\n"
    "  the map size for the memory figure (default 1000).\n"
    "Exit codes: 0 measured (goals missed or not), 1 the data could not be read, 2 bad command line.\n";

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
const char* verdict(bool ok) { return ok ? "ok" : "MISSED"; }

// One core: the process pinned, OpenCV on one thread (CHOLMOD, simplicial here, starts none).
int pinToOneCore() {
  cv::setNumThreads(1);
  return test::pinToOneCore();
}

std::string loadSequence(const std::string& dir, int maxFrames, Sequence& s) {
  auto loaded = tum::loadDataset(dir);
  if (auto* e = std::get_if<std::string>(&loaded)) return *e;
  const tum::Dataset& ds = std::get<tum::Dataset>(loaded);
  if (!ds.intrinsics) return dir + ": no camera-intrinsics.txt";
  s.dir = dir;
  s.cam.fx = ds.intrinsics->fx;
  s.cam.fy = ds.intrinsics->fy;
  s.cam.cx = ds.intrinsics->cx;
  s.cam.cy = ds.intrinsics->cy;
  s.cam.bf = 0.0762 * s.cam.fx;  // as explorb-slam-offline: the Kinect v1's virtual baseline
  s.depthFactor = ds.depthFactor;
  for (const tum::Frame& fr : ds.frames) {
    if (maxFrames > 0 && static_cast<int>(s.gray.size()) >= maxFrames) break;
    cv::Mat gray = cv::imread(fr.rgbPath, cv::IMREAD_GRAYSCALE), depth = cv::imread(fr.depthPath, cv::IMREAD_UNCHANGED);
    if (gray.empty() || depth.empty() || depth.type() != CV_16UC1 || depth.size() != gray.size() ||
        (!s.gray.empty() && gray.size() != s.gray.front().size())) {
      return fr.rgbPath + " / " + fr.depthPath +
             ": cannot read (expected 8-bit colour and 16-bit depth, all of one size)";
    }
    s.gray.push_back(std::move(gray));
    s.depth.push_back(std::move(depth));
    s.stamps.push_back(fr.rgbStamp);
  }
  return s.gray.size() < 2 ? dir + ": fewer than 2 frames" : std::string();
}

struct Sample {
  double buildMs{0}, trackMs{0}, mappingMs{0};
  double snapshotMs{-1};  // the last frame of a run: a map snapshot taken then
  std::uint64_t buildAllocs{0}, trackAllocs{0};
  std::size_t index{0};  // in its run
  bool keyframe{false};
  LocalMappingReport mapping;  // at keyframes
};

// 1., 2. and 5.: the sequence through the SLAM as the tasks run it, on one thread. Per frame:
// buildFrame, then the tracking task's part (Tracker::track, and at a keyframe prepareMapping and
// applyMapping), then at a keyframe the local-mapping task's part (runMapping), each timed and its
// allocations counted apart.
std::vector<Sample> trackSequence(const Sequence& seq, MapShape& shape, int& lost) {
  OrbExtractor orb(OrbOptions{}, seq.gray.front().cols, seq.gray.front().rows);
  Tracker tracker(seq.cam, orb.scales(), orb.invSigma2());
  BundleAdjuster adjuster;
  MappingWork work;
  Frame frame;
  std::vector<Sample> out(seq.gray.size());
  lost = 0;
  for (std::size_t i = 0; i < seq.gray.size(); ++i) {
    Sample& s = out[i];
    s.index = i;
    const test::AllocationScope buildScope;
    const auto t0 = Clock::now();
    buildFrame(orb, seq.gray[i], seq.depth[i], seq.depthFactor, seq.stamps[i], frame);
    const auto t1 = Clock::now();
    s.buildAllocs = buildScope.count();
    s.buildMs = ms(t0, t1);
    const test::AllocationScope trackScope;
    auto t2 = Clock::now();
    const TrackingResult r = tracker.track(frame);
    s.keyframe = r.keyframe;
    if (r.keyframe) tracker.prepareMapping(work);
    s.trackMs = ms(t2, Clock::now());
    s.trackAllocs = trackScope.count();
    if (r.keyframe) {
      const auto t3 = Clock::now();
      runMapping(work, seq.cam, orb.scales(), orb.invSigma2(), adjuster, TrackerOptions{}.mapping);
      s.mappingMs = ms(t3, Clock::now());
      const test::AllocationScope applyScope;
      t2 = Clock::now();
      tracker.applyMapping(work);
      s.trackMs += ms(t2, Clock::now());
      s.trackAllocs += applyScope.count();
      s.mapping = tracker.lastMapping();
    }
    lost += r.state == TrackingState::Ok ? 0 : 1;
  }
  shape = shapeOf(tracker.map());
  const auto t0 = Clock::now();
  const auto snapshot = takeSnapshot(tracker.map());
  out.back().snapshotMs = ms(t0, Clock::now());
  return out;
}

void trackingRows(const std::vector<Sample>& samples, int runs, int lost, const MapShape& shape) {
  std::vector<double> build, track, total;
  for (const Sample& s : samples) {
    build.push_back(s.buildMs);
    track.push_back(s.trackMs);
    total.push_back(s.buildMs + s.trackMs);
  }
  std::printf(
      "\n== tracking per frame, ms (%zu frames = %d run(s) of the sequence; per run: %d not tracked, %d keyframes, %d "
      "map points)\n",
      samples.size(), runs, lost, shape.keyframes, shape.points);
  std::printf("  %-40s %9s %9s %9s   %-14s %s\n", "", "median", "p99", "max", "goal", "");
  row("ORB + Frame (buildFrame)", stats(build), "", "");
  row("tracking task (track + mapping hand-off)", stats(track), "", "");
  const Stats t = stats(total);
  row("total per frame: median", t, "median <= 15", verdict(t.p50 <= kMedianGoalMs));
  row("total per frame: p99", t, "p99 <= 33", verdict(t.p99 <= kP99GoalMs));
  note("the local-mapping task's work (runMapping) is timed on its own below; the tracking task's share of it");
  note(
      "(prepareMapping, applyMapping) is in its row. Every frame counts, each run's first (map initialisation) "
      "included.");
  if (samples.size() < 100) note("p99 of fewer than 100 frames is the largest frame time");
  std::vector<double> snapshot;
  for (const Sample& s : samples) {
    if (s.snapshotMs >= 0) snapshot.push_back(s.snapshotMs);
  }
  if (!snapshot.empty()) {
    std::printf("  map snapshot (takeSnapshot) of the final map, %d keyframes, %d points: median %.2f ms of %zu\n",
                shape.keyframes, shape.points, stats(snapshot).p50, snapshot.size());
    note("taken by the tracking task only when a reader asks (SnapshotChannel); it allocates, O(map)");
  }
}

void allocationRows(const std::vector<Sample>& samples) {
  std::printf("\n== heap allocations per frame after %d warm-up frames (operator new calls on this thread; goal 0)\n",
              kWarmUpFrames);
  if (samples.empty() || samples.back().index < static_cast<std::size_t>(kWarmUpFrames)) {
    note("not measured: the sequence has no frames after the warm-up (give more --frames)");
    return;
  }
  std::printf("  %-40s %9s %9s %9s   %-14s %s\n", "", "median", "p99", "max", "goal", "frames");
  for (const bool keyframe : {false, true}) {
    std::vector<double> build, track;
    for (const Sample& s : samples) {
      if (s.index < static_cast<std::size_t>(kWarmUpFrames) || s.keyframe != keyframe) continue;
      build.push_back(static_cast<double>(s.buildAllocs));
      track.push_back(static_cast<double>(s.trackAllocs));
    }
    const std::string n = std::to_string(build.size()) + (keyframe ? " keyframe frames" : " other frames");
    if (build.empty()) {
      note("no " + std::string(keyframe ? "keyframe frames" : "frames without a keyframe") + " after the warm-up");
      continue;
    }
    const Stats b = stats(build), t = stats(track);
    const std::string kind = keyframe ? ", keyframe" : ", no keyframe";
    std::printf("  %-40s %9.0f %9.0f %9.0f   %-14s %s  %s\n", ("ORB + Frame" + kind).c_str(), b.p50, b.p99, b.max, "0",
                verdict(b.max == 0), n.c_str());
    std::printf("  %-40s %9.0f %9.0f %9.0f   %-14s %s  %s\n", ("tracking task" + kind).c_str(), t.p50, t.p99, t.max,
                "0", verdict(t.max == 0), n.c_str());
  }
  note(
      "ORB + Frame: the extractor reuses its own buffers; what remains is inside OpenCV (cv::GaussianBlur's filter "
      "engine,");
  note(
      "cv::resize, cv::FAST per level: tests/unit/SlamOrbTest.cpp), plus the Frame's depth and grid vectors growing "
      "when");
  note("a frame needs more room than any before.");
  note(
      "tracking task, other frames: buffers grow only when a frame needs more room than any before. At keyframes: the");
  note("map grows (Map::addKeyFrame's shared copy of the Frame, new MapPoints with descriptor Mats and observation");
  note("vectors, covisibility map nodes), and the mapping work's buffers grow with the window.");
  note("Not counted: cv::Mat data and cv::AutoBuffer (cv::fastMalloc calls malloc directly), so any descriptor clone");
  note("is counted by its cv::Mat header allocation only.");
}

// 2.: the local-mapping task's work per keyframe (triangulation and local BA), from the samples.
void localMappingRows(const std::vector<Sample>& samples) {
  std::vector<double> times;
  double freeKfs = 0, fixedKfs = 0, points = 0, observations = 0, iterations = 0, removed = 0, created = 0;
  for (const Sample& smp : samples) {
    if (!smp.keyframe || smp.index == 0) continue;
    const LocalMappingReport& r = smp.mapping;
    times.push_back(smp.mappingMs);
    freeKfs += r.freeKeyframes;
    fixedKfs += r.fixedKeyframes;
    points += r.points;
    observations += r.observations;
    iterations += r.ba.iterations;
    removed += r.removed;
    created += r.created;
  }
  std::printf(
      "\n== local mapping per keyframe (runMapping: triangulation + local BA), ms (%zu keyframes after each run's "
      "first)\n",
      times.size());
  if (times.empty()) {
    note("not measured: the tracker inserted no keyframe after the first");
    return;
  }
  const Stats s = stats(times);
  row("runMapping (mapping/)", s, "each <= 300", verdict(s.max <= kBaGoalMs));
  const double n = static_cast<double>(times.size());
  std::printf(
      "    mean problem: %.1f free + %.1f fixed keyframes, %.0f points (%.0f new), %.0f observations, %.1f LM "
      "iterations, %.0f removed\n",
      freeKfs / n, fixedKfs / n, points / n, created / n, observations / n, iterations / n, removed / n);
}

// 3.: ORB extraction alone next to cv::ORB with the same parameters, frame by frame in the same loop.
// Share of the 30 px cells of the image holding at least one keypoint.
double spread(const std::vector<cv::KeyPoint>& kps, int width, int height) {
  const int cols = (width + 29) / 30, rows = (height + 29) / 30;
  std::vector<char> hit(static_cast<std::size_t>(cols * rows), 0);
  for (const cv::KeyPoint& k : kps)
    hit[static_cast<std::size_t>(static_cast<int>(k.pt.y) / 30 * cols + static_cast<int>(k.pt.x) / 30)] = 1;
  return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / static_cast<double>(hit.size());
}

void peerRows(const Sequence& seq, int runs) {
  OrbExtractor orb(OrbOptions{}, seq.gray.front().cols, seq.gray.front().rows);
  const OrbOptions& o = orb.options();
  const cv::Ptr<cv::ORB> peer = cv::ORB::create(o.features, o.scaleFactor, o.levels, o.edgeThreshold, 0, 2,
                                                cv::ORB::HARRIS_SCORE, o.patchSize, o.fastThreshold);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  orb.extract(seq.gray.front(), kps, desc);  // warm-up, not timed
  peer->detectAndCompute(seq.gray.front(), cv::noArray(), kps, desc);
  std::vector<double> ours, theirs;
  double oursKps = 0, theirKps = 0, oursSpread = 0, theirSpread = 0;
  for (int run = 0; run < runs; ++run) {
    for (const cv::Mat& g : seq.gray) {
      const auto t0 = Clock::now();
      orb.extract(g, kps, desc);
      const auto t1 = Clock::now();
      oursKps += static_cast<double>(kps.size());
      oursSpread += spread(kps, g.cols, g.rows);
      const auto t2 = Clock::now();
      peer->detectAndCompute(g, cv::noArray(), kps, desc);
      const auto t3 = Clock::now();
      theirKps += static_cast<double>(kps.size());
      theirSpread += spread(kps, g.cols, g.rows);
      ours.push_back(ms(t0, t1));
      theirs.push_back(ms(t2, t3));
    }
  }
  const double n = static_cast<double>(ours.size());
  std::printf(
      "\n== peer: ORB extraction alone vs OpenCV %s cv::ORB, ms (%zu frames = %d run(s), the two alternating)\n",
      CV_VERSION, ours.size(), runs);
  std::printf("  %-40s %9s %9s %9s   %s\n", "", "median", "p99", "max", "keypoints, 30 px cells covered (means)");
  const Stats a = stats(ours), b = stats(theirs);
  std::printf("  %-40s %9.2f %9.2f %9.2f   %.0f, %.1f %%\n", "explorb OrbExtractor::extract", a.p50, a.p99, a.max,
              oursKps / n, 100 * oursSpread / n);
  std::printf("  %-40s %9.2f %9.2f %9.2f   %.0f, %.1f %%\n", "cv::ORB::detectAndCompute", b.p50, b.p99, b.max,
              theirKps / n, 100 * theirSpread / n);
  std::printf("  ratio of medians (explorb / cv::ORB): %.2f\n", b.p50 > 0 ? a.p50 / b.p50 : 0.0);
  std::printf("    cv::ORB::create(%d, %.1f, %d levels, edge %d, Harris score (its default), patch %d, FAST %d)\n",
              o.features, static_cast<double>(o.scaleFactor), o.levels, o.edgeThreshold, o.patchSize, o.fastThreshold);
  note("tracking as a whole: no peer on this machine (no ORB-SLAM2/3 or other RGB-D SLAM library installed): no ratio");
}

bool positive(const std::string& s, int& v) {
  char* end = nullptr;
  const long n = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || n < 1 || n > 1'000'000) return false;
  v = static_cast<int>(n);
  return true;
}

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-bench-slam: %s\n%s", why.c_str(), kUsage);
  return 2;
}

}  // namespace
}  // namespace explorb::bench

int main(int argc, char** argv) {
  using namespace explorb::bench;
  const std::vector<std::string> a(argv + 1, argv + argc);
  std::string dir;
  int frames = 0, keyframes = 1000;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool hasValue = i + 1 < a.size();
    if (a[i] == "--help" || a[i] == "-h") {
      std::printf("%s", kUsage);
      return 0;
    }
    if (a[i] == "--tum" && hasValue)
      dir = a[++i];
    else if (a[i] == "--frames" && hasValue) {
      if (!positive(a[++i], frames)) return usage("--frames expects a whole number in 1..1000000, got '" + a[i] + "'");
    } else if (a[i] == "--keyframes" && hasValue) {
      if (!positive(a[++i], keyframes))
        return usage("--keyframes expects a whole number in 1..1000000, got '" + a[i] + "'");
    } else {
      return usage("bad or incomplete argument '" + a[i] + "'");
    }
  }
  if (dir.empty()) {
    const char* env = std::getenv("EXPLORB_DATA_DIR");
    dir = std::string(env != nullptr && *env != '\0' ? env : EXPLORB_DEFAULT_DATA_DIR) + "/rgbd/7scenes-50";
  }
  const int cpu = pinToOneCore();
  std::printf("explorb-bench-slam: %s\n", dir.c_str());
  if (!std::filesystem::is_directory(dir)) {
    std::printf("  every row skipped: no dataset at %s (give --tum DIR or set EXPLORB_DATA_DIR)\n", dir.c_str());
    return 0;
  }
  Sequence seq;
  if (const std::string e = loadSequence(dir, frames, seq); !e.empty()) {
    std::fprintf(stderr, "explorb-bench-slam: every row skipped: cannot load the sequence: %s\n", e.c_str());
    return 1;
  }
  std::printf("  %zu frames %dx%d, fx %.1f; %s; OpenCV threads: 1\n", seq.gray.size(), seq.gray.front().cols,
              seq.gray.front().rows, seq.cam.fx,
              cpu >= 0 ? ("pinned to CPU " + std::to_string(cpu)).c_str() : "NOT pinned (sched_setaffinity failed)");
  if (seq.gray.front().cols != 640 || seq.gray.front().rows != 480) note("the goals are for 640x480 frames");

  const int runs = static_cast<int>((kMinSamples + seq.gray.size() - 1) / seq.gray.size());
  MapShape shape;
  int lost = 0;
  std::vector<Sample> samples;
  for (int run = 0; run < runs; ++run) {
    const std::vector<Sample> one = trackSequence(seq, shape, lost);
    samples.insert(samples.end(), one.begin(), one.end());
  }
  trackingRows(samples, runs, lost, shape);
  allocationRows(samples);
  localMappingRows(samples);
  peerRows(seq, runs);
  memoryRows(seq, shape, keyframes);
  return 0;
}
