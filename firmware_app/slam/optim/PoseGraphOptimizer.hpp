#pragma once
// SE(3) pose-graph optimisation (issue 7: loop closing's essential-graph optimisation, as
// ORB-SLAM2's OptimizeEssentialGraph but rigid, since RGB-D depth fixes the scale).
//
// Vertices are camera poses T_cw (world to camera), perturbed on the left as Se3.hpp:
// T_cw <- exp(xi) T_cw, xi = (omega, v). An edge (i, j) measures the relative motion
// T_ij = T_cw,i T_cw,j^-1 (camera j to camera i); its error is the twist
//   e = log(T_ij^-1 T_cw,i T_cw,j^-1)      (zero when the poses agree with the measurement)
// and the cost is sum_e e^T Info e. Jacobians (analytic, the exact ones, not J ~ I):
//   de/dxi_i =  J_l(e)^-1 Ad(T_ij^-1)
//   de/dxi_j = -J_l(e)^-1 Ad(T_ij^-1 T_cw,i T_cw,j^-1)
// with J_l^-1 SE(3)'s exact inverse left Jacobian [Jw^-1 0; -Jw^-1 Q Jw^-1 Jw^-1] (Barfoot,
// State Estimation for Robotics, 7.86, in the rotation-first order). Exact, because loop
// closures leave edges with errors of several degrees, where the first-order J ~ I bends the
// steps (and the test of the Jacobians against numeric ones can then be tight).
//
// Solver: Levenberg-Marquardt on the normal equations H dx = -g, H sparse (a 6 x 6 block per free
// vertex and one per edge between free vertices), factorised by CHOLMOD (the symbolic analysis
// once per call: the pattern does not change). Damping as the bundle adjuster's (Marquardt):
// H_ii += lambda * max(H_ii, 1e-6); a step is accepted if the cost decreases (lambda /= 10), else
// rejected (lambda *= 10, up to 10 tries per iteration). Converged when no damped step lowers the
// cost, when a step is below 1e-12 (rad, m) in every component, or when an accepted step lowers
// the cost by less than 1e-10 of it; otherwise it stops after `iterations` linearisations.
//
// Gauge: vertices with fixed[v] != 0 do not move (`fixed` may be shorter than Tcw: the missing
// entries are free). If none is fixed, vertex 0 is held for the call. Every connected component
// needs a held vertex for a unique optimum (the damping keeps a free-floating one near its start).
// Edges with a vertex out of range or i == j are ignored. Information matrices must be symmetric
// positive semi-definite. Allocates (a worker's call, not a real-time path); thread-safe
// (no shared state: one CHOLMOD factor per call).
#include <vector>

#include "firmware_app/slam/geometry/Se3.hpp"

namespace explorb::slam {

struct PoseGraphEdge {
  int i{0}, j{0};            // vertices
  SE3 Tij{SE3::Identity()};  // measured relative motion Tcw_i * Tcw_j^-1 (camera j to camera i)
  Eigen::Matrix<double, 6, 6> information{Eigen::Matrix<double, 6, 6>::Identity()};  // of the twist error (omega, v)
};

struct PoseGraphOptions {
  int iterations{20};  // linearisations at most
  double initialLambda{1e-6};
};

struct PoseGraphReport {
  int iterations{0};                    // linearisations done
  double initialChi2{0}, finalChi2{0};  // sum over the (valid) edges of e^T Info e
  double millis{0};                     // wall time of the call
  bool converged{false};                // stopped by a convergence test, not by the iteration limit
};

// Optimises the free poses in place (see above).
PoseGraphReport optimizePoseGraph(std::vector<SE3>& Tcw, const std::vector<char>& fixed,
                                  const std::vector<PoseGraphEdge>& edges, const PoseGraphOptions& o = {});

// The error of one edge and its Jacobians for left perturbations of T_cw,i and T_cw,j (the terms
// the optimiser linearises; public for the numeric-vs-analytic test).
struct PoseGraphEdgeTerms {
  Vec6 error;
  Mat6 dI, dJ;  // de / dxi_i, de / dxi_j
};
[[nodiscard]] PoseGraphEdgeTerms poseGraphEdgeTerms(const SE3& Tcw_i, const SE3& Tcw_j, const SE3& Tij);
// The edge's cost e^T Info e at the two poses (no Jacobians).
[[nodiscard]] double poseGraphEdgeChi2(const SE3& Tcw_i, const SE3& Tcw_j, const PoseGraphEdge& e);

// SE(3)'s exact inverse left Jacobian at a twist (omega, v): log(exp(d) exp(xi)) = xi + J_l(xi)^-1 d + O(d^2).
[[nodiscard]] Mat6 leftJacobianInverseSE3(const Vec6& xi);

// logSE3 (the inverse of expSE3) is in geometry/Se3.hpp, next to expSE3.

}  // namespace explorb::slam
