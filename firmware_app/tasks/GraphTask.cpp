#include "firmware_app/tasks/GraphTask.hpp"

#include <Eigen/Geometry>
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
  if (!writer_) return;
  if (mapping::Pose2 o; origins_ != nullptr && origins_->take(o)) origin_ = o;
  const slam::SE3 Tms = mapFromSlam(CameraMount{}, origin_);
  vertices_.resize(g.graph.vertices.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const formats::Vertex& v = g.graph.vertices[i];
    const slam::SE3 Twc = Tms * v.Twc;
    const Eigen::Quaterniond q(Twc.linear());
    auto& out = vertices_[i];
    out = {};
    out.id = static_cast<std::uint32_t>(v.id);
    out.pose.position = {Twc.translation().x(), Twc.translation().y(), Twc.translation().z()};
    out.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    out.hallucinated = v.hallucinated;
  }
  edges_.resize(g.graph.edges.size());
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const formats::Edge& e = g.graph.edges[i];
    edges_[i] = {static_cast<std::uint32_t>(g.graph.vertices[static_cast<std::size_t>(e.from)].id),
                 static_cast<std::uint32_t>(g.graph.vertices[static_cast<std::size_t>(e.to)].id),
                 static_cast<std::uint8_t>(e.kind), e.weight, static_cast<std::uint32_t>(e.sharedObservations)};
  }
  dds::PoseGraph m{};
  m.header.stamp.sec = static_cast<std::int32_t>(now / rt::kNanosPerSecond);
  m.header.stamp.nanosec = static_cast<std::uint32_t>(now % rt::kNanosPerSecond);
  m.header.frame_id = const_cast<char*>("map");
  dds::borrow(m.vertices, vertices_.data(), static_cast<std::uint32_t>(vertices_.size()));
  dds::borrow(m.edges, edges_.data(), static_cast<std::uint32_t>(edges_.size()));
  m.log_spanning_trees = g.logTrees;  // -inf: not connected
  m.d_optimality = g.dOptimality;
  if (writer_->write(m).ok()) counters_.published.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace explorb::app
