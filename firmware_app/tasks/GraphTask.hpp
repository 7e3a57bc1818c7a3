#pragma once
// graph_extraction (SPEC section 3: 2 Hz, budget 100 ms, wq:mapping): asks the tracking task for a
// map snapshot, turns the one that arrived since the last run into the weighted pose graph
// (graph/Extraction.hpp, kept up to date from the previous snapshot by graph/IncrementalExtraction.hpp:
// usually only the local-BA window changed), scores it (log t(G), D-opt) and publishes it through
// telemetry/PoseGraphWriter (rt/explorb/pose_graph), its vertices in the map (MapFrame.hpp: the SLAM's origin comes
// from the navigation task once tracking started); the latest graph is kept for the decision task (latest()). Thin
// glue: the algorithms are graph/.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "firmware_app/graph/IncrementalExtraction.hpp"
#include "drivers/formats/PoseGraph.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/tasks/MapFrame.hpp"
#include "firmware_app/telemetry/PoseGraphWriter.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/sched/Task.hpp"

namespace explorb::app {

struct ScoredGraph {
  formats::PoseGraph graph;
  std::uint64_t mapVersion{0};
  double logTrees{0}, dOptimality{0};
};

struct GraphCounters {
  std::atomic<std::uint64_t> graphs{0}, published{0}, vertices{0}, edges{0};
  std::atomic<double> logTrees{0}, dOptimality{0};
};

class GraphTask final : public rt::Runnable {
 public:
  // `origins`: the base's pose in the map where the SLAM started, when it is known (until then,
  // and without one, `start`). `budget`: the task table's, which sizes a rebuild's slice.
  GraphTask(slam::SnapshotChannel& snapshots, const slam::RgbdCamera& cam, std::vector<float> invSigma2,
            telemetry::PoseGraphWriter writer, const mapping::Pose2& start, rt::Nanos budget,
            rt::Mailbox<mapping::Pose2>* origins)
      : snapshots_(snapshots),
        extractor_(cam, std::move(invSigma2), extractorOptions(budget)),
        writer_(std::move(writer)),
        origin_(start),
        origins_(origins) {}
  void run(const rt::TaskContext& ctx) noexcept override;
  [[nodiscard]] const GraphCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const std::vector<float>& invSigma2() const noexcept { return extractor_.invSigma2(); }
  [[nodiscard]] int rebuildSlicePoints() const noexcept { return extractor_.options().rebuildSlicePoints; }
  // For the decision task (one reader): the newest graph since its last call.
  [[nodiscard]] bool latest(std::shared_ptr<const ScoredGraph>& out) noexcept { return latest_.take(out); }

 private:
  void publish(const ScoredGraph& g, rt::Nanos now);
  // A rebuild's slice gets 40 % of the budget (the rest is the run's incremental update, which a
  // slice sits beside), at the rate measured for it: 20,000 points of the bookstore's 1,500-keyframe
  // map (184k points, whose rebuild in one run took 380 ms of the 100 ms budget) in about 40 ms.
  static constexpr double kRebuildPointsPerMilli = 500;
  static constexpr double kRebuildShareOfBudget = 0.4;
  static graph::IncrementalOptions extractorOptions(rt::Nanos budget) {
    graph::IncrementalOptions o;
    o.rebuildSlicePoints = static_cast<int>(kRebuildPointsPerMilli * kRebuildShareOfBudget * rt::toMillis(budget));
    return o;
  }

  slam::SnapshotChannel& snapshots_;
  graph::IncrementalExtractor extractor_;  // holds the previous snapshot between runs
  telemetry::PoseGraphWriter writer_;      // inactive without DDS
  mapping::Pose2 origin_;
  rt::Mailbox<mapping::Pose2>* origins_;
  rt::Mailbox<std::shared_ptr<const ScoredGraph>> latest_;
  std::uint64_t lastVersion_{~std::uint64_t{0}};
  GraphCounters counters_;
};

}  // namespace explorb::app
