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
// A full rebuild (every term from scratch, into a pair table of its own) instead:
//   - on the first run, and after reset();
//   - when more than `fullRebuildFraction` of the points changed (a loop closure or a global BA
//     moves everything: subtracting and adding every term would cost twice a rebuild);
//   - every `fullRebuildEvery`-th run, which bounds the drift of adding and subtracting terms in
//     floating point.
// A rebuild takes `rebuildSlicePoints` points of its snapshot a run (0: all in the run that starts
// it), so that no run pays for the whole map (graph_extraction's 100 ms budget on a 1,500-keyframe
// map). While the periodic rebuild is under way, the table it replaces keeps serving, updated
// incrementally; when the rebuilt table is whole it replaces that one and is brought from its
// (older) snapshot to the newest like any run. After a loop or a global BA the old table is of no
// use: until the rebuild is whole, extract() returns no graph (lastWasFresh() false) and the caller
// keeps the last one it had.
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
  int rebuildSlicePoints{0};        // live points of a rebuild per run; 0: a rebuild is done in the run that starts it
};

class IncrementalExtractor {
 public:
  IncrementalExtractor(const slam::RgbdCamera& cam, std::vector<float> invSigma2, IncrementalOptions o = {})
      : cam_(cam), invSigma2_(std::move(invSigma2)), o_(o) {}
  [[nodiscard]] const std::vector<float>& invSigma2() const noexcept { return invSigma2_; }
  [[nodiscard]] const IncrementalOptions& options() const noexcept { return o_; }

  // The pose graph of `map`; keeps `map` as the reference for the next call. Empty, and
  // lastWasFresh() false, while a rebuild after a loop or a global BA is not yet whole.
  [[nodiscard]] PoseGraph extract(std::shared_ptr<const slam::MapSnapshot> map);
  void reset();  // forget the previous snapshot: the next extract() rebuilds

  // The last extract(): the points whose term was computed (all live ones on a full rebuild, the
  // changed ones otherwise, each subtracted and added again, plus a rebuild's slice), edges whose
  // information was recomputed, whether a rebuild was completed, whether a graph was returned,
  // and whether a rebuild is under way.
  [[nodiscard]] int pointsRecomputed() const noexcept { return pointsRecomputed_; }
  [[nodiscard]] int edgesRecomputed() const noexcept { return edgesRecomputed_; }
  [[nodiscard]] bool lastWasFullRebuild() const noexcept { return lastFull_; }
  [[nodiscard]] bool lastWasFresh() const noexcept { return fresh_; }
  [[nodiscard]] bool rebuilding() const noexcept { return buildTarget_ != nullptr; }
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

  using PairTable = std::vector<std::vector<Pair>>;  // by keyframe id a: its pairs with later keyframes, by b

  [[nodiscard]] static bool ordered(const slam::MapSnapshot& map);
  static void indexKeyframes(const slam::MapSnapshot& map, std::vector<int>& vertexById);
  void markChangedKeyframes(const slam::MapSnapshot& before, const slam::MapSnapshot& now);
  [[nodiscard]] bool pointChanged(const slam::MapSnapshot& mapBefore, const slam::MapSnapshot::PointView* before,
                                  const slam::MapSnapshot& mapNow, const slam::MapSnapshot::PointView* now) const;
  void addTerm(const slam::MapSnapshot& map, const std::vector<int>& vertexById, const slam::MapSnapshot::PointView& p,
               bool add, PairTable& table);
  static void accumulate(const Observer& a, const Observer& b, bool add, PairTable& table);
  [[nodiscard]] bool changed(int id) const noexcept;
  void startBuild(std::shared_ptr<const slam::MapSnapshot> map);
  void continueBuild();
  [[nodiscard]] bool catchUp(const slam::MapSnapshot& map);
  [[nodiscard]] PoseGraph edges(const slam::MapSnapshot& map);

  slam::RgbdCamera cam_;
  std::vector<float> invSigma2_;
  IncrementalOptions o_;
  std::shared_ptr<const slam::MapSnapshot> previous_;  // the snapshot pairs_ is of (null: pairs_ serves nothing)
  std::vector<int> vertexBefore_, vertexNow_;  // keyframe id -> vertex index in previous_ / the new snapshot, -1: none
  std::vector<char> keyframeChanged_;          // by id: moved, new or culled since previous_
  PairTable pairs_;
  std::shared_ptr<const slam::MapSnapshot> buildTarget_;  // the snapshot a rebuild is of (null: none under way)
  std::vector<int> buildVertex_;                          // its keyframe index
  PairTable buildPairs_;                                  // the rebuild's table, whole once buildNext_ reaches the end
  std::size_t buildNext_{0};                              // the next of its points to add
  std::vector<std::size_t> changedPoints_;                // scratch
  std::vector<Observer> observers_;                       // scratch
  int sinceFull_{0};                                      // runs since the last full rebuild
  int pointsRecomputed_{0}, edgesRecomputed_{0};
  bool lastFull_{false}, fresh_{false};
};

}  // namespace explorb::graph
