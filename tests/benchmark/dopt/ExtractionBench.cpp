#include "tests/benchmark/dopt/ExtractionBench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "firmware_app/graph/Extraction.hpp"
#include "firmware_app/graph/IncrementalExtraction.hpp"
#include "tests/support/Percentiles.hpp"

namespace explorb::bench {
namespace {

using slam::Vec3;
using Clock = std::chrono::steady_clock;
using SnapshotPtr = std::shared_ptr<const slam::MapSnapshot>;

constexpr int kWindow = 20;  // local BA: the newest keyframes, moved with their points
constexpr int kFullRuns = 9, kIncrementalRuns = 40;
constexpr double kTol = 1e-9;
const std::vector<float> kInvSigma2 = {1.0F, 0.694F, 0.482F, 0.335F, 0.233F, 0.162F, 0.112F, 0.078F};

// A corridor walk: keyframe k 0.1 m after k - 1, looking along +z with a slow yaw; ids with gaps
// (one keyframe in 8 culled). Each keyframe makes `perKeyframe` points 2-5 m ahead, each seen by
// it and the next 1-7 keyframes (about 5 observations a point, ~500 points a keyframe); keypoints at
// the exact projections, random octaves, 80 % with depth.
slam::MapSnapshot corridor(int keyframes, int perKeyframe) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> span(2, 8), octave(0, 7);
  const slam::RgbdCamera cam;
  slam::MapSnapshot s;
  std::vector<std::vector<int>> seen(static_cast<std::size_t>(keyframes));
  for (int k = 0; k < keyframes; ++k) {
    slam::SE3 Twc = slam::SE3::Identity();
    Twc.linear() = Eigen::AngleAxisd(0.1 * std::sin(0.02 * k), Vec3::UnitY()).toRotationMatrix();
    Twc.translation() = Vec3(0.1 * k, 0.05 * std::sin(0.1 * k), 0);
    slam::MapSnapshot::KeyFrameView kf;
    kf.id = k + k / 7;
    kf.Tcw = Twc.inverse();
    s.keyframes.push_back(kf);
    for (int i = 0; i < perKeyframe; ++i) {
      slam::MapSnapshot::PointView p;
      p.Xw = Twc * Vec3{1.5 * u(rng) + 0.3, 1.0 * u(rng), 3.5 + 1.5 * u(rng)};
      const int last = std::min(keyframes - 1, k + span(rng) - 1);
      for (int j = k; j <= last; ++j) seen[static_cast<std::size_t>(j)].push_back(static_cast<int>(s.points.size()));
      s.points.push_back(p);
    }
  }
  std::vector<std::vector<slam::MapSnapshot::Observation>> observations(s.points.size());
  for (std::size_t k = 0; k < s.keyframes.size(); ++k) {
    slam::MapSnapshot::KeyFrameView& kf = s.keyframes[k];
    auto f = std::make_shared<slam::Frame>();
    f->width = 640;
    f->height = 480;
    kf.points.assign(seen[k].size(), -1);
    for (const int p : seen[k]) {
      const Vec3 Xc = kf.Tcw * s.points[static_cast<std::size_t>(p)].Xw;
      const Vec3 uvr = cam.project(Xc);
      observations[static_cast<std::size_t>(p)].emplace_back(kf.id, static_cast<int>(f->keypoints.size()));
      kf.points[f->keypoints.size()] = p;
      f->keypoints.emplace_back(static_cast<float>(uvr.x()), static_cast<float>(uvr.y()), 31.0F, -1.0F, 0.0F,
                                octave(rng));
      f->depth.push_back(u(rng) > -0.6 ? static_cast<float>(Xc.z()) : 0.0F);
    }
    kf.features = f;
  }
  s.setObservations(observations);
  return s;
}

// What a BA over `first..` keyframes does: those poses and every point they see moved a little.
SnapshotPtr moved(const slam::MapSnapshot& s, std::size_t first, double by) {
  auto m = std::make_shared<slam::MapSnapshot>(s);
  std::vector<char> inWindow(static_cast<std::size_t>(s.keyframes.back().id) + 1, 0);
  for (std::size_t k = first; k < m->keyframes.size(); ++k) {
    slam::Vec6 xi;
    xi << 0.002, -0.001, 0.003, 0.01, -0.005, 0.008;
    m->keyframes[k].Tcw = slam::expSE3(by * xi) * m->keyframes[k].Tcw;
    inWindow[static_cast<std::size_t>(m->keyframes[k].id)] = 1;
  }
  for (slam::MapSnapshot::PointView& p : m->points) {
    const auto seenFromWindow = [&](const auto& o) { return inWindow[static_cast<std::size_t>(o.first)] != 0; };
    if (std::ranges::any_of(m->observationsOf(p), seenFromWindow)) {
      p.Xw += by * Vec3(0.004, -0.003, 0.006);
    }
  }
  return m;
}

// The largest relative difference of information and weight between two graphs (infinity when the
// vertices or edges differ).
double maxRelDiff(const formats::PoseGraph& a, const formats::PoseGraph& b) {
  if (a.vertices.size() != b.vertices.size() || a.edges.size() != b.edges.size()) return INFINITY;
  double worst = 0;
  for (std::size_t k = 0; k < b.edges.size(); ++k) {
    const formats::Edge &x = a.edges[k], &y = b.edges[k];
    if (x.from != y.from || x.to != y.to || x.sharedObservations != y.sharedObservations) return INFINITY;
    worst = std::max(worst, (x.information - y.information).norm() / y.information.norm());
    worst = std::max(worst, std::fabs(x.weight - y.weight) / std::max(y.weight, 1e-300));
  }
  return worst;
}

}  // namespace

bool extractionRows(int keyframes, int pointsPerKeyframe) {
  const slam::RgbdCamera cam;
  const slam::MapSnapshot base = corridor(keyframes, pointsPerKeyframe);
  const std::size_t window = base.keyframes.size() - std::min<std::size_t>(kWindow, base.keyframes.size());
  // Two local-BA states (the window moved one way, then the other) and a global BA.
  const SnapshotPtr localA = moved(base, window, 1), localB = moved(base, window, -1), global = moved(base, 0, 1);
  const std::size_t observations = base.observations.size();
  std::printf(
      "\n== graph_extraction (budget 100 ms): %zu keyframes, %zu points, %zu observations; local BA = the last %d\n",
      base.keyframes.size(), base.points.size(), observations, kWindow);
  std::printf("   keyframes and every point they see moved; global BA = everything moved. ms per extraction\n");

  std::vector<double> full;
  formats::PoseGraph reference;
  for (int r = 0; r < kFullRuns; ++r) {
    const auto t0 = Clock::now();
    reference = graph::extractPoseGraph(r % 2 == 0 ? *localA : *localB, cam, kInvSigma2);
    full.push_back(ms(t0, Clock::now()));
  }
  const test::Percentiles f = test::percentiles(full);

  // Incremental, local BA after local BA: without the periodic rebuild (the incremental path
  // alone), then as graph_extraction runs it (a full rebuild every 20th run).
  double worst = 0;
  auto incrementalRuns = [&](int every, const SnapshotPtr& a, const SnapshotPtr& b, int& points, int& fulls,
                             int slice = 0) {
    graph::IncrementalOptions o;
    o.fullRebuildEvery = every;
    o.rebuildSlicePoints = slice;
    graph::IncrementalExtractor x(cam, kInvSigma2, o);
    (void)x.extract(a);
    std::vector<double> t;
    points = 0;
    fulls = 0;
    for (int r = 0; r < kIncrementalRuns; ++r) {
      const SnapshotPtr& s = r % 2 == 0 ? b : a;
      const auto t0 = Clock::now();
      const formats::PoseGraph g = x.extract(s);
      t.push_back(ms(t0, Clock::now()));
      points += x.pointsRecomputed();
      fulls += x.lastWasFullRebuild() ? 1 : 0;
      if (r >= kIncrementalRuns - 2 && x.lastWasFresh())
        worst = std::max(worst, maxRelDiff(g, graph::extractPoseGraph(*s, cam, kInvSigma2)));
    }
    return t;
  };
  int points = 0, fulls = 0;
  const std::vector<double> incr = incrementalRuns(1'000'000, localA, localB, points, fulls);
  const test::Percentiles i = test::percentiles(incr);
  const int pointsPerRun = points / kIncrementalRuns;
  const std::vector<double> every20 = incrementalRuns(20, localA, localB, points, fulls);
  const test::Percentiles e = test::percentiles(every20);
  double mean20 = 0;
  for (const double t : every20) mean20 += t / static_cast<double>(every20.size());
  int globalFulls = 0;
  const std::vector<double> globalRuns = incrementalRuns(1'000'000, localA, global, points, globalFulls);
  const test::Percentiles gb = test::percentiles(globalRuns);
  // As graph_extraction runs it: a rebuild adds 20,000 points a run (GraphTask::extractorOptions).
  constexpr int kSlice = 20'000;
  int slicedFulls = 0, slicedGlobalFulls = 0;
  const test::Percentiles es = test::percentiles(incrementalRuns(20, localA, localB, points, slicedFulls, kSlice));
  const test::Percentiles gs =
      test::percentiles(incrementalRuns(1'000'000, localA, global, points, slicedGlobalFulls, kSlice));

  std::printf("  %-40s %8s %8s %8s (%3s) | %9s\n", "", "p50", "p99", "max", "n", "full/this");
  std::printf("  %-40s %8.2f %8.2f %8.2f (%3zu) |\n", "full rebuild (extractPoseGraph)", f.p50, f.p99, f.max, f.runs);
  std::printf("  %-40s %8.2f %8.2f %8.2f (%3zu) | %8.1fx   %d of %zu points recomputed a run\n",
              "incremental, local BA", i.p50, i.p99, i.max, i.runs, f.p50 / i.p50, pointsPerRun, base.points.size());
  std::printf("  %-40s %8.2f %8.2f %8.2f (%3zu) | %8.1fx   mean %.2f ms (%d full rebuilds)\n",
              "incremental, local BA, rebuild every 20", e.p50, e.p99, e.max, e.runs, f.p50 / mean20, mean20, fulls);
  std::printf("  %-40s %8.2f %8.2f %8.2f (%3zu) | %8.1fx   %d of %zu runs full rebuilds\n",
              "incremental, local/global BA alternating", gb.p50, gb.p99, gb.max, gb.runs, f.p50 / gb.p50, globalFulls,
              gb.runs);
  std::printf("  %-40s %8.2f %8.2f %8.2f (%3zu) |            %d rebuilds completed, 20,000 points a run\n",
              "local BA, rebuild every 20, sliced", es.p50, es.p99, es.max, es.runs, slicedFulls);
  std::printf("  %-40s %8.2f %8.2f %8.2f (%3zu) |            %d rebuilds completed (no graph while one is under way)\n",
              "local/global BA alternating, sliced", gs.p50, gs.p99, gs.max, gs.runs, slicedGlobalFulls);
  const bool ok = worst <= kTol;
  const auto singular = std::count_if(reference.edges.begin(), reference.edges.end(),
                                      [](const formats::Edge& ed) { return ed.weight == 0; });
  std::printf(
      "    graph: %zu edges (%td singular: weight 0); incremental vs full: max relative difference %.1e (information, "
      "weights)%s\n",
      reference.edges.size(), singular, worst, ok ? "" : "   DISAGREE (tolerance 1e-9)");
  std::printf("    full/this of the every-20 row: full p50 over the mean (the rebuilds included).\n");
  return ok;
}

}  // namespace explorb::bench
