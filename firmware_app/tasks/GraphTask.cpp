#include "firmware_app/tasks/GraphTask.hpp"

#include <cmath>

#include "firmware_app/decision/DOptimality.hpp"

namespace explorb::app {

void GraphTask::run(const rt::TaskContext& ctx) noexcept {
  slam::SnapshotChannel::Ptr snapshot;
  const bool got = snapshots_.take(snapshot);
  snapshots_.request();  // for the next run: tracking takes it after its next frame
  if (!got || !snapshot || snapshot->version == lastVersion_) return;
  lastVersion_ = snapshot->version;
  auto scored = std::make_shared<ScoredGraph>();
  scored->graph = extractor_.extract(snapshot);
  if (!extractor_.lastWasFresh()) return;  // a rebuild after a loop is under way: the last graph stands
  scored->mapVersion = snapshot->version;
  std::vector<decision::WeightedEdge> weighted;
  for (const formats::Edge& e : scored->graph.edges) {
    if (e.weight > 0) weighted.push_back({e.from, e.to, e.weight});
  }
  const int n = static_cast<int>(scored->graph.vertices.size());
  scored->logTrees = decision::logSpanningTrees(n, weighted);
  scored->dOptimality = std::isfinite(scored->logTrees) ? std::exp(decision::logDOptimality(n, scored->logTrees)) : 0.0;
  counters_.graphs.fetch_add(1, std::memory_order_relaxed);
  counters_.vertices.store(static_cast<std::uint64_t>(n), std::memory_order_relaxed);
  counters_.edges.store(scored->graph.edges.size(), std::memory_order_relaxed);
  counters_.logTrees.store(scored->logTrees, std::memory_order_relaxed);
  counters_.dOptimality.store(scored->dOptimality, std::memory_order_relaxed);
  publish(*scored, ctx.now);
  latest_.publish(std::move(scored));
}

void GraphTask::publish(const ScoredGraph& g, rt::Nanos now) {
  if (!writer_.active()) return;
  if (mapping::Pose2 o; origins_ != nullptr && origins_->take(o)) origin_ = o;
  if (writer_.write(g.graph, mapFromSlam(CameraMount{}, origin_), g.logTrees, g.dOptimality, now)) {
    counters_.published.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace explorb::app
