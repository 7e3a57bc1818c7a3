#include "firmware_app/graph/PoseGraph.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace explorb::graph {

double dOptimality(const Mat6& information) {
  if (!information.allFinite()) return 0;
  const Mat6 symmetric = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(symmetric, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0) return 0;
  return std::exp(eig.eigenvalues().array().log().mean());
}

}  // namespace explorb::graph
