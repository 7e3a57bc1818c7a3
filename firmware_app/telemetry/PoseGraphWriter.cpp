#include "firmware_app/telemetry/PoseGraphWriter.hpp"

namespace explorb::telemetry {

PoseGraphWriter::PoseGraphWriter(const dds::Participant* participant, std::string* refused) {
  if (participant != nullptr) writer_ = makeWriter<dds::PoseGraph>(*participant, "rt/explorb/pose_graph", refused);
}

bool PoseGraphWriter::write(const formats::PoseGraph& g, const Eigen::Isometry3d& Tms, double logTrees,
                            double dOptimality, rt::Nanos stamp) {
  if (!writer_) return false;
  vertices_.resize(g.vertices.size());
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const formats::Vertex& v = g.vertices[i];
    const Eigen::Isometry3d Twc = Tms * v.Twc;
    const Eigen::Quaterniond q(Twc.linear());
    auto& out = vertices_[i];
    out = {};
    out.id = static_cast<std::uint32_t>(v.id);
    out.pose.position = {Twc.translation().x(), Twc.translation().y(), Twc.translation().z()};
    out.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    out.hallucinated = v.hallucinated;
  }
  edges_.resize(g.edges.size());
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const formats::Edge& e = g.edges[i];
    edges_[i] = {static_cast<std::uint32_t>(g.vertices[static_cast<std::size_t>(e.from)].id),
                 static_cast<std::uint32_t>(g.vertices[static_cast<std::size_t>(e.to)].id),
                 static_cast<std::uint8_t>(e.kind), e.weight, static_cast<std::uint32_t>(e.sharedObservations)};
  }
  dds::PoseGraph m{};
  stampHeader(m.header, stamp, "map");
  dds::borrow(m.vertices, vertices_.data(), static_cast<std::uint32_t>(vertices_.size()));
  dds::borrow(m.edges, edges_.data(), static_cast<std::uint32_t>(edges_.size()));
  m.log_spanning_trees = logTrees;
  m.d_optimality = dOptimality;
  return writer_->write(m).ok();
}

}  // namespace explorb::telemetry
