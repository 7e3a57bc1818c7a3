#pragma once
// The weighted pose graph kept up to date from one map snapshot to the next (graph_extraction's
// 2 Hz runs): extractPoseGraph's result (Extraction.hpp) to floating-point accumulation, for the
// work of what changed. H_c''s off-diagonal blocks are sums over map points: point p adds
// -H_ap Hpp^-1 H_pb to the block of every pair (a, b) of keyframes that see it. Between two
// snapshots usually only the local-BA window (~20 keyframes and their points) and a few new
// keyframes and points differ, so the extractor keeps the previous snapshot (shared, read-only:
// the inputs of every point's term) and recomputes only the points whose term may have changed:
// its position or observation list changed, an observer moved, is new or was culled, or the point
// is new or erased. For those it subtracts the old term (from the previous snapshot's values) and
// adds the new one. Per keyframe pair it keeps the accumulated block and shared point count (also
// below minShared: a pair may reach it later), and redoes an edge's eigen-decomposition and weight
// only when its block or one of its two poses changed.
//
// A full rebuild (every term from scratch, the pair table refilled) instead:
//   - on the first run, and after reset();
//   - when more than `fullRebuildFraction` of the points changed (a loop closure or a global BA
//     moves everything: subtracting and adding every term would cost twice a rebuild);
//   - every `fullRebuildEvery`-th run, which bounds the drift of adding and subtracting terms in
//     floating point.
// Caches are keyed by keyframe id (stable across snapshots; vertex indices are the snapshot's order
// and shift when a keyframe is culled) and map point id (the snapshot's point index). The snapshot's
// keyframes must come by increasing, non-negative id (takeSnapshot's order, so that vertex order and
// id order agree); any other snapshot is handed to extractPoseGraph and the next run rebuilds.
// A plain library: no threads. It allocates (graph_extraction runs on wq:mapping, not real-time),
// O(keyframes + covisible pairs) tables that are reused from run to run.
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "firmware_app/graph/Extraction.hpp"

namespace explorb::graph {

struct IncrementalOptions {
  ExtractionOptions extraction;
  double fullRebuildFraction{0.5};  // of the live points changed
  int fullRebuildEvery{200};        // runs (1: always a full rebuild): at 2 Hz, every 100 s, well under 1 % of runs
};

class IncrementalExtractor {
 public:
  IncrementalExtractor(const slam::RgbdCamera& cam, std::vector<float> invSigma2, IncrementalOptions o = {})
      : cam_(cam), invSigma2_(std::move(invSigma2)), o_(o) {}

  // The pose graph of `map`; keeps `map` as the reference for the next call.
  [[nodiscard]] PoseGraph extract(std::shared_ptr<const slam::MapSnapshot> map);
  void reset();  // forget the previous snapshot: the next extract() rebuilds

  // The last extract(): the points whose term was computed (all live ones on a full rebuild, the
  // changed ones otherwise, each subtracted and added again), edges whose information was
  // recomputed, and whether it was a full rebuild.
  [[nodiscard]] int pointsRecomputed() const noexcept { return pointsRecomputed_; }
  [[nodiscard]] int edgesRecomputed() const noexcept { return edgesRecomputed_; }
  [[nodiscard]] bool lastWasFullRebuild() const noexcept { return lastFull_; }
  // The accumulated block (a, b) of H_c' for keyframe ids a < b and its shared points (nullptr:
  // they share none), from the last extract(): what the tests compare with reducedCameraHessian.
  [[nodiscard]] const Mat6* block(int a, int b, int* shared = nullptr) const;

 private:
  // Keyframe pair (a, b), a < b by id: the sum of its shared points' terms, their count, and the
  // edge made of them (valid while !stale).
  struct Pair {
    int b{0};
    int shared{0};
    bool stale{true};
    Mat6 block{Mat6::Zero()};
    Mat6 information{Mat6::Zero()};
    double weight{0};
  };
  struct Observer {  // one observation of the point being marginalised
    int id;
    Eigen::Matrix<double, 6, 3> Hcp;        // J_c^T Omega J_p
    Eigen::Matrix<double, 3, 6> HppInvHpc;  // Hpp^-1 Hcp^T
  };

  [[nodiscard]] static bool ordered(const slam::MapSnapshot& map);
  static void indexKeyframes(const slam::MapSnapshot& map, std::vector<int>& vertexById);
  void markChangedKeyframes(const slam::MapSnapshot& before, const slam::MapSnapshot& now);
  [[nodiscard]] bool pointChanged(const slam::MapSnapshot& mapBefore, const slam::MapSnapshot::PointView* before,
                                  const slam::MapSnapshot& mapNow, const slam::MapSnapshot::PointView* now) const;
  void addTerm(const slam::MapSnapshot& map, const std::vector<int>& vertexById, const slam::MapSnapshot::PointView& p, bool add);
  void accumulate(const Observer& a, const Observer& b, bool add);
  [[nodiscard]] bool changed(int id) const noexcept;
  void rebuild(const slam::MapSnapshot& map);
  [[nodiscard]] PoseGraph edges(const slam::MapSnapshot& map);

  slam::RgbdCamera cam_;
  std::vector<float> invSigma2_;
  IncrementalOptions o_;
  std::shared_ptr<const slam::MapSnapshot> previous_;
  std::vector<int> vertexBefore_, vertexNow_;  // keyframe id -> vertex index in previous_ / the new snapshot, -1: none
  std::vector<char> keyframeChanged_;           // by id: moved, new or culled since previous_
  std::vector<std::vector<Pair>> pairs_;        // by keyframe id a: its pairs with later keyframes, by b
  std::vector<std::size_t> changedPoints_;      // scratch
  std::vector<Observer> observers_;             // scratch
  int sinceFull_{0};                            // incremental runs since the last full rebuild
  int pointsRecomputed_{0}, edgesRecomputed_{0};
  bool lastFull_{false};
};

}  // namespace explorb::graph
