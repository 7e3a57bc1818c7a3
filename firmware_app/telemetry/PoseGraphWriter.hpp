#pragma once
// rt/explorb/pose_graph (latched): the weighted pose graph in the map frame, its log t(G) and D-opt.
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "drivers/formats/PoseGraph.hpp"
#include "firmware_app/telemetry/Publisher.hpp"

namespace explorb::telemetry {

class PoseGraphWriter {
 public:
  // The writer, or none when there is no participant or DDS refuses the topic (`refused` says why).
  explicit PoseGraphWriter(const dds::Participant* participant, std::string* refused = nullptr);

  // `Tms`: the SLAM's world in the map, applied to every vertex. logTrees -inf: not connected.
  // False when there is no writer or the write failed.
  bool write(const formats::PoseGraph& g, const Eigen::Isometry3d& Tms, double logTrees, double dOptimality,
             rt::Nanos stamp);
  [[nodiscard]] bool active() const noexcept { return writer_.has_value(); }

 private:
  std::optional<dds::Writer<dds::PoseGraph>> writer_;
  std::vector<explorb_msgs_msg_dds__PoseGraphVertex_> vertices_;  // grown to the graph's size, then reused
  std::vector<explorb_msgs_msg_dds__PoseGraphEdge_> edges_;
};

}  // namespace explorb::telemetry
