// explorb-bench-slam, memory after N keyframes: a Map grown to N keyframes from the sequence's
// real frames (cycled), each keyframe built the way Tracker::insertKeyframe builds one: the frame
// copied in by Map::addKeyFrame with its matched points observed, then a new map point for every
// close keypoint with depth that matched nothing (at least the 100 nearest). "Matched" here:
// keypoint i observes the point at keypoint i of one of the W previous keyframes (i mod W picks
// which) while that point has fewer observations than the tracked map's mean (the track length);
// W and the track length come from the tracked map, so points, observations and covisibility grow
// roughly as there; the rows print both shapes side by side.
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <utility>

#include <chrono>

#include "firmware_app/slam/features/OrbExtractor.hpp"
#include "firmware_app/slam/loop/GlobalBa.hpp"
#include "firmware_app/slam/loop/LoopClosing.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/topology/TaskTable.hpp"
#include "tests/support/AllocCounter.hpp"
#include "tests/benchmark/slam/SlamBench.hpp"

namespace explorb::bench {
namespace {

using namespace explorb::slam;

constexpr std::size_t kDistinctFrames = 100;  // frames built once and cycled through
constexpr double kCloseDepth = 3.0;           // TrackerOptions::closeDepth

// Bytes the allocator has handed out and not got back: small chunks (uordblks) plus mmap'd
// blocks (hblkhd: every allocation >= 128 KiB, e.g. the Map's keyframe vector).
double heapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

double rssBytes() {
  std::ifstream in("/proc/self/statm");
  double size = 0, resident = 0;
  in >> size >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

constexpr double kMiB = 1024.0 * 1024.0;

}  // namespace

MapShape shapeOf(const Map& map) {
  MapShape s;
  s.keyframes = map.keyframes();
  s.points = map.points();
  double observations = 0, covisible = 0;
  for (int p = 0; p < map.points(); ++p) observations += static_cast<double>(map.point(p).observations.size());
  for (int k = 0; k < map.keyframes(); ++k) covisible += static_cast<double>(map.keyframe(k).covisibility.size());
  if (s.keyframes > 0) {
    s.pointsPerKeyframe = static_cast<double>(s.points) / s.keyframes;
    s.covisiblePerKeyframe = covisible / s.keyframes;
  }
  if (s.points > 0) s.observationsPerPoint = observations / s.points;
  return s;
}

void globalBaRows(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2);
void loopCopyRows(const Map& map);

void memoryRows(const Sequence& seq, const MapShape& tracked, int keyframes) {
  std::printf("\n== memory after %d keyframes (a Map grown from the sequence's frames; no goal set in issue 6)\n",
              keyframes);
  OrbExtractor orb(OrbOptions{}, seq.gray.front().cols, seq.gray.front().rows);
  std::vector<Frame> frames(std::min(seq.gray.size(), kDistinctFrames));
  for (std::size_t i = 0; i < frames.size(); ++i)
    buildFrame(orb, seq.gray[i], seq.depth[i], seq.depthFactor, seq.stamps[i], frames[i]);
  const std::size_t trackLength =
      tracked.observationsPerPoint > 0
          ? static_cast<std::size_t>(std::clamp(std::lround(tracked.observationsPerPoint), 2L, 8L))
          : 3;
  const std::size_t window = static_cast<std::size_t>(
      std::clamp(std::lround(tracked.covisiblePerKeyframe / 2), 1L, 10L));  // half: each edge has two ends
  std::vector<int> matched;
  std::vector<std::pair<float, int>> fresh;
  matched.reserve(2000);
  fresh.reserve(2000);

  const double heap0 = heapBytes(), rss0 = rssBytes();
  Map map;
  for (int k = 0; k < keyframes; ++k) {
    const Frame& f = frames[static_cast<std::size_t>(k) % frames.size()];
    matched.assign(f.size(), -1);
    for (std::size_t i = 0; i < f.size(); ++i) {  // keypoint i: a point of one of the `window` previous keyframes
      const int source = k - 1 - static_cast<int>(i % window);
      if (source < 0 || i >= map.keyframe(source).points.size()) continue;
      const int p = map.keyframe(source).points[i];
      if (p >= 0 && map.point(p).observations.size() < trackLength) matched[i] = p;
    }
    const int kf = map.addKeyFrame(f, matched);
    fresh.clear();
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (matched[i] < 0 && f.depth[i] > 0) fresh.emplace_back(f.depth[i], static_cast<int>(i));
    }
    std::sort(fresh.begin(), fresh.end());
    for (std::size_t n = 0; n < fresh.size(); ++n) {
      if (static_cast<double>(fresh[n].first) > kCloseDepth && n >= 100) break;
      const cv::KeyPoint& kp = f.keypoints[static_cast<std::size_t>(fresh[n].second)];
      (void)map.addPoint(seq.cam.unproject(kp.pt.x, kp.pt.y, static_cast<double>(fresh[n].first)), kf, fresh[n].second);
    }
  }
  const double heap1 = heapBytes(), rss1 = rssBytes();
  const MapShape grown = shapeOf(map);

  std::printf("  %-34s %10s %10s %12s\n", "", "before", "after", "per keyframe");
  std::printf("  %-34s %8.1f MiB %6.1f MiB %8.1f KiB   (total %.1f MiB)\n", "heap in use (mallinfo2)", heap0 / kMiB,
              heap1 / kMiB, (heap1 - heap0) / keyframes / 1024.0, (heap1 - heap0) / kMiB);
  std::printf("  %-34s %8.1f MiB %6.1f MiB %8.1f KiB   (total %.1f MiB)\n", "resident set (/proc/self/statm)",
              rss0 / kMiB, rss1 / kMiB, (rss1 - rss0) / keyframes / 1024.0, (rss1 - rss0) / kMiB);
  std::printf("  %-34s %10s %10s %12s %12s\n", "map shape", "keyframes", "points", "points/kf", "obs/point");
  std::printf("  %-34s %10d %10d %12.1f %12.2f   covisible kfs/kf %.1f\n", "  grown here", grown.keyframes,
              grown.points, grown.pointsPerKeyframe, grown.observationsPerPoint, grown.covisiblePerKeyframe);
  std::printf("  %-34s %10d %10d %12.1f %12.2f   covisible kfs/kf %.1f\n", "  tracked map", tracked.keyframes,
              tracked.points, tracked.pointsPerKeyframe, tracked.observationsPerPoint, tracked.covisiblePerKeyframe);
  note("heap = uordblks + hblkhd (cv::Mat data included: OpenCV allocates through malloc); " +
       std::to_string(frames.size()) + " distinct frames cycled; a keyframe observes points of the " +
       std::to_string(window) + " previous keyframes, each point followed for up to " + std::to_string(trackLength) +
       " keyframes");
  note("sizeof(KeyFrame) " + std::to_string(sizeof(KeyFrame)) + " B + its shared Frame of " +
       std::to_string(sizeof(Frame)) + " B (the FeatureGrid's CSR arrays on the heap); sizeof(MapPoint) " +
       std::to_string(sizeof(MapPoint)) + " B; the keyframe vector's spare capacity (it doubles) is counted too");

  // map_snapshot's work on a map of this size (SPEC budget 50 ms): the copy graph_extraction reads.
  std::vector<double> ms;
  std::size_t allocations = 0;
  for (int run = 0; run < 7; ++run) {
    const test::AllocationScope scope;
    const auto t0 = std::chrono::steady_clock::now();
    std::shared_ptr<const MapSnapshot> snapshot = takeSnapshot(map);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    allocations = scope.count();
    snapshot.reset();  // freed by the reader (graph_extraction), not timed here
  }
  const Stats t = stats(ms);
  std::printf("  %-34s median %.2f ms, max %.2f ms of %zu; %zu heap allocations each (map_snapshot budget 50 ms)\n",
              "takeSnapshot of the grown map", t.p50, t.max, ms.size(), allocations);
  // What map_snapshot does: the pool's slot written again, the reader having let go of it.
  SnapshotPool pool(1);
  ms.clear();
  for (int run = 0; run < 8; ++run) {
    const test::AllocationScope scope;
    const auto t0 = std::chrono::steady_clock::now();
    SnapshotPool::Ptr snapshot = pool.take(map);
    if (run > 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    allocations = scope.count();
  }
  const Stats pooled = stats(ms);
  std::printf("  %-34s median %.2f ms, max %.2f ms of %zu; %zu heap allocations each (%.2fx the fresh copy's median)\n",
              "  into a reused slot (SnapshotPool)", pooled.p50, pooled.max, ms.size(), allocations,
              pooled.p50 / t.p50);
  loopCopyRows(map);
  globalBaRows(map, seq.cam, orb.invSigma2());
}

// What tracking copies for a loop candidate of the newest keyframe, on tracking's thread: the
// verification's part (every candidate) against the whole copy (what every candidate cost before
// the correction's part waited for a verified loop).
void loopCopyRows(const Map& map) {
  const int keyframe = map.keyframes() - 1, candidate = map.keyframes() / 2;
  std::vector<double> first, whole;
  for (int run = 0; run < 7; ++run) {
    LoopWork w;
    auto t0 = std::chrono::steady_clock::now();
    prepareVerification(map, keyframe, {candidate}, LoopClosingOptions{}, w);
    first.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    t0 = std::chrono::steady_clock::now();
    prepareLoop(map, keyframe, {candidate}, LoopClosingOptions{}, w);
    whole.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const Stats a = stats(first), b = stats(whole);
  std::printf("  %-34s median %.2f ms, max %.2f ms of %zu (peer, the whole copy: median %.2f ms, %.1fx)\n",
              "loop candidate's copy (verification)", a.p50, a.max, first.size(), b.p50,
              a.p50 > 0 ? b.p50 / a.p50 : 0.0);
}

// loop_closing's work on a map of this size (SPEC budget 2 s): the global BA in the task's slices
// of globalBaSliceMillis(loop_closing's budget), and its peer, the same BA in one run. The grown map's observations do
// not agree with its poses (every keyframe at the origin), so the cost is not the tracked map's;
// the problem's size and sparsity are, and they set the time per iteration.
void globalBaRows(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2) {
  constexpr int kIterations = 10;  // ORB-SLAM2's
  BundleAdjuster adjuster;
  double slicedTotal = 0;
  for (const double slice :
       {globalBaSliceMillis(explorb::rt::toMillis(explorb::app::table::budgetOf("loop_closing"))), 0.0}) {
    GlobalBaWork w;
    auto t0 = std::chrono::steady_clock::now();
    const std::shared_ptr<const MapSnapshot> snapshot = takeSnapshot(map);  // map_snapshot's part
    const double snapshotMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    prepareGlobalBa(*snapshot, cam, invSigma2, w, kIterations);  // loop_closing's
    const double prepareMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::vector<double> slices;
    bool done = false;
    while (!done) {
      t0 = std::chrono::steady_clock::now();
      done = runGlobalBa(w, cam, adjuster, slice);
      slices.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    double total = 0;
    for (double m : slices) total += m;
    const Stats st = stats(slices);
    if (slice > 0) {
      slicedTotal = total;
      std::printf(
          "  %-34s %d iterations in %zu slices of at most %.0f ms: slice median %.0f ms, max %.0f ms, total %.0f ms;"
          " copy: snapshot %.0f ms, then prepareGlobalBa %.0f ms; %d cams, %zu points, %zu observations\n",
          "global BA of the grown map", w.report.iterations, slices.size(), slice, st.p50, st.max, total, snapshotMs,
          prepareMs, static_cast<int>(w.cams.size()), w.pts.size(), w.obs.size());
    } else {
      std::printf("  %-34s %d iterations in one run: %.0f ms (sliced / one run: %.2f)\n",
                  "  peer: the same BA unsliced", w.report.iterations, total, total > 0 ? slicedTotal / total : 0.0);
    }
  }
}

}  // namespace explorb::bench
