#pragma once
// The weighted pose graph from a snapshot of the SLAM map (issue 8, the paper's section 2.2):
// the camera-point Hessian of the bundle-adjustment problem from the reprojection Jacobians
// (Gauss-Newton, each observation weighted by its octave's information as in the SLAM), the map
// points marginalised with the Schur complement (their 3x3 blocks inverted one by one), giving the
// reduced camera Hessian H_c'. Keyframe pairs sharing at least `minShared` points become edges.
//
// An edge's 6x6 information is minus the off-diagonal block of H_c' for the pair, with both
// cameras' perturbations expressed in the first camera's frame (so that moving the two together,
// which the points cannot see, is the block's null direction); it is made symmetric positive
// semi-definite by taking its symmetric part and setting negative eigenvalues to zero (the
// reference code took general eigenvalues of the raw, unsymmetrised block). Its weight is
// gamma = D-opt = exp(mean log eigenvalue); the D-opt of an SE(3) information is the same in any
// frame, since an adjoint has determinant 1.
#include <map>
#include <utility>
#include <vector>

#include "drivers/formats/PoseGraph.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"

namespace explorb::graph {

// The graph's types are the floor's (drivers/formats/PoseGraph.hpp): g2o files and the ground
// station carry the same.
using formats::dOptimality;
using formats::Edge;
using formats::EdgeKind;
using formats::Mat6;
using formats::PoseGraph;
using formats::Vertex;
using slam::SE3;
using slam::Vec3;

struct ExtractionOptions {
  int minShared{50};  // SPEC section 5: the reference code's covisibility threshold
};

// H_c' by blocks, vertex indices (the snapshot's keyframe order), camera-frame twists
// (T_cw <- exp(xi) T_cw, rotation first): what the test checks against a dense Schur complement.
struct ReducedCameraHessian {
  std::vector<Mat6> diagonal;
  std::map<std::pair<int, int>, Mat6> offDiagonal;  // (i, j), i < j: block (i, j)
  std::map<std::pair<int, int>, int> shared;        // points seen by both
  int points{0}, observations{0};                   // used (points seen by two keyframes or more)
};

// Off-diagonal blocks only for pairs that share at least `minShared` points (0: every pair that shares one).
[[nodiscard]] ReducedCameraHessian reducedCameraHessian(const slam::MapSnapshot& map, const slam::RgbdCamera& cam,
                                                        const std::vector<float>& invSigma2, int minShared = 0);

// The reference: a full rebuild from the snapshot (IncrementalExtraction.hpp keeps it up to date).
[[nodiscard]] PoseGraph extractPoseGraph(const slam::MapSnapshot& map, const slam::RgbdCamera& cam,
                                         const std::vector<float>& invSigma2, const ExtractionOptions& o = {});

// An edge's information from its off-diagonal block (i, j) of H_c' and the two cameras' poses
// (see above): the symmetric part of -block Ad(T_ji), negative eigenvalues set to zero.
[[nodiscard]] Mat6 edgeInformation(const Mat6& block, const SE3& Tciw, const SE3& Tcjw);

// The twist adjoint of T for (omega, v): exp(Ad_T xi) = T exp(xi) T^-1.
[[nodiscard]] Mat6 adjoint(const SE3& T);

}  // namespace explorb::graph
