#include "drivers/formats/PoseGraph.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace explorb::formats {

double dOptimality(const Mat6& information) {
  if (!information.allFinite()) return 0;
  const Mat6 symmetric = 0.5 * (information + information.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(symmetric, Eigen::EigenvaluesOnly);
  // Numerically singular counts as singular: an eigenvalue this small against the largest is rounding
  // (one that extraction clipped to zero comes back as +-1e-16 of the norm), and its log would make
  // gamma rounding noise rather than 0.
  constexpr double kSingular = 1e-10;
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= kSingular * eig.eigenvalues().maxCoeff())
    return 0;
  return std::exp(eig.eigenvalues().array().log().mean());
}

}  // namespace explorb::formats
