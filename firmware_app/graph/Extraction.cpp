#include "firmware_app/graph/Extraction.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <unordered_map>

#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::graph {

Mat6 adjoint(const SE3& T) {
  Mat6 A = Mat6::Zero();
  A.topLeftCorner<3, 3>() = T.linear();
  A.bottomRightCorner<3, 3>() = T.linear();
  A.bottomLeftCorner<3, 3>() = slam::hat(T.translation()) * T.linear();
  return A;
}

ReducedCameraHessian reducedCameraHessian(const slam::MapSnapshot& map, const slam::RgbdCamera& cam,
                                          const std::vector<float>& invSigma2, int minShared) {
  ReducedCameraHessian h;
  const auto n = map.keyframes.size();
  h.diagonal.assign(n, Mat6::Zero());
  std::unordered_map<int, int> vertexOf;  // keyframe id -> vertex index
  for (std::size_t v = 0; v < n; ++v) vertexOf[map.keyframes[v].id] = static_cast<int>(v);
  // The pairs worth a block: a first pass counts the points each pair shares (dense n x n table).
  std::vector<int> slot(n * n, 0);
  std::vector<int> observers;
  for (const slam::MapSnapshot::PointView& p : map.points) {
    observers.clear();
    for (const auto& [kf, kp] : map.observationsOf(p)) {
      if (const auto it = vertexOf.find(kf); it != vertexOf.end()) observers.push_back(it->second);
    }
    for (const int a : observers) {
      for (const int b : observers) {
        if (a < b) ++slot[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)];
      }
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      int& s = slot[i * n + j];
      const bool wanted = s > 0 && s >= minShared;
      s = wanted ? static_cast<int>(pairs.size()) : -1;
      if (wanted) pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  std::vector<Mat6> blocks(pairs.size(), Mat6::Zero());
  std::vector<int> shared(pairs.size(), 0);
  struct Seen {
    int vertex;
    Eigen::Matrix<double, 6, 3> Hcp;        // J_c^T Omega J_p
    Eigen::Matrix<double, 3, 6> HppInvHpc;  // Hpp^-1 Hcp^T
  };
  std::vector<Seen> seen;
  for (const slam::MapSnapshot::PointView& p : map.points) {
    if (p.count < 2) continue;
    seen.clear();
    slam::Mat3 Hpp = slam::Mat3::Zero();
    for (const auto& [kf, kp] : map.observationsOf(p)) {
      const auto it = vertexOf.find(kf);
      if (it == vertexOf.end()) continue;
      const slam::MapSnapshot::KeyFrameView& k = map.keyframes[static_cast<std::size_t>(it->second)];
      const slam::Observation obs = k.features->observation(static_cast<std::size_t>(kp), cam, invSigma2);
      const slam::ReprojectionTerms t = slam::reprojection(cam, k.Tcw, p.Xw, obs);
      if (!t.inFront) continue;
      const double w = obs.information;
      h.diagonal[static_cast<std::size_t>(it->second)] += w * t.dPose.transpose() * t.dPose;
      Hpp += w * t.dPoint.transpose() * t.dPoint;
      seen.push_back({it->second, w * t.dPose.transpose() * t.dPoint, Eigen::Matrix<double, 3, 6>::Zero()});
    }
    if (seen.size() < 2) continue;
    const Eigen::LDLT<slam::Mat3> ldlt(Hpp);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) continue;  // a point depth cannot fix
    ++h.points;
    h.observations += static_cast<int>(seen.size());
    for (Seen& s : seen) {
      s.HppInvHpc = ldlt.solve(s.Hcp.transpose());
      h.diagonal[static_cast<std::size_t>(s.vertex)] -= s.Hcp * s.HppInvHpc;
    }
    for (const Seen& a : seen) {
      for (const Seen& b : seen) {
        if (b.vertex <= a.vertex) continue;
        const int k = slot[static_cast<std::size_t>(a.vertex) * n + static_cast<std::size_t>(b.vertex)];
        if (k < 0) continue;
        blocks[static_cast<std::size_t>(k)].noalias() -= a.Hcp * b.HppInvHpc;  // block (a, b) = -H_ap Hpp^-1 H_pb
        ++shared[static_cast<std::size_t>(k)];
      }
    }
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (shared[k] == 0) continue;
    h.offDiagonal.emplace(pairs[k], blocks[k]);
    h.shared.emplace(pairs[k], shared[k]);
  }
  return h;
}

Mat6 edgeInformation(const Mat6& block, const SE3& Tciw, const SE3& Tcjw) {
  // Camera j's twist in camera i's frame: xi_j = Ad(T_ji) eta, T_ji = T_cj T_ci^-1.
  const Mat6 coupling = -block * adjoint(Tcjw * Tciw.inverse());
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(0.5 * (coupling + coupling.transpose()));
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
}

PoseGraph extractPoseGraph(const slam::MapSnapshot& map, const slam::RgbdCamera& cam,
                           const std::vector<float>& invSigma2, const ExtractionOptions& o) {
  PoseGraph g;
  for (const slam::MapSnapshot::KeyFrameView& k : map.keyframes) g.vertices.push_back({k.id, k.Tcw.inverse(), false});
  const ReducedCameraHessian h = reducedCameraHessian(map, cam, invSigma2, o.minShared);
  for (const auto& [key, block] : h.offDiagonal) {
    const int shared = h.shared.at(key);
    if (shared < o.minShared) continue;
    const auto [i, j] = key;
    const Mat6 information = edgeInformation(block, map.keyframes[static_cast<std::size_t>(i)].Tcw,
                                             map.keyframes[static_cast<std::size_t>(j)].Tcw);
    Edge e;
    e.from = i;
    e.to = j;
    e.kind = EdgeKind::Covisibility;
    e.information = information;
    e.weight = dOptimality(information);
    e.sharedObservations = shared;
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace explorb::graph
