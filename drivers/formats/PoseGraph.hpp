#pragma once
// The paper's weighted pose graph (section 2.2, SPEC section 5): keyframes as vertices, edges with a
// 6x6 relative information and its scalar weight gamma = D-opt(information). Vertices are referred
// to by index here; `id` is the keyframe id (what g2o files and rt/explorb/pose_graph carry).
// Information matrices are in the SLAM's tangent order (omega, v): rotation first.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace explorb::formats {

using SE3 = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

enum class EdgeKind : std::uint8_t { Covisibility = 0, Odometry = 1, LoopClosure = 2 };

struct Vertex {
  int id{0};
  SE3 Twc{SE3::Identity()};  // the camera in the map
  bool hallucinated{false};
};

struct Edge {
  int from{0}, to{0};  // vertex indices
  EdgeKind kind{EdgeKind::Covisibility};
  Mat6 information{Mat6::Zero()};
  double weight{0};  // gamma = dOptimality(information)
  int sharedObservations{0};
};

struct PoseGraph {
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
};

// gamma of a 6x6 information: exp(mean log eigenvalue) of its symmetric part (a Cholesky-free
// determinant^(1/6)); 0 when it is not positive definite (an edge that informs nothing), also
// numerically (smallest eigenvalue <= 1e-10 of the largest), so that gamma does not depend on rounding.
[[nodiscard]] double dOptimality(const Mat6& information);

}  // namespace explorb::formats
