#pragma once
// The linear algebra of the bundle adjuster (an implementation detail of BundleAdjuster.hpp):
// the indexing of the free variables, the block pattern of the reduced camera system, the
// linearisation (U_i = sum Jc^T w Jc 6x6 per free camera, V_p 3x3 per free point, W_ip = sum
// Jc^T w Jp 6x3 per (free camera, free point) pair, gradients g = J^T w r), the damped Schur
// complement S = U - W V^-1 W^T assembled block by block into a fixed CSC pattern (upper
// triangle) and factorised by CHOLMOD, and the back-substitution of the points.
// A point whose damped 3x3 block is not positive definite is left out of S and not moved.
#include <vector>

#include "firmware_app/slam/optim/BundleAdjuster.hpp"

namespace explorb::slam {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;

struct BaWeights {
  bool robust{false};
  double chi2Stereo{7.815}, chi2Mono{5.991};
};

class BaSystem {
 public:
  // Indexes the free variables (a camera is free unless fixed or == gaugeCamera) and the active
  // observations (active[k] != 0, indices valid), and builds the pattern of S.
  // `relative` (may be null, must outlive the calls): relative-pose terms between cameras.
  void setup(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts, const std::vector<BaObservation>& obs,
             const std::vector<char>& active, int gaugeCamera, const std::vector<PoseGraphEdge>* relative = nullptr);
  // U, V, W, g at the estimates Tcw / Xw (indexed as cams / pts). Observations behind their
  // camera contribute nothing. Returns how many contributed.
  int linearize(const RgbdCamera& cam, const std::vector<SE3>& Tcw, const std::vector<Vec3>& Xw,
                const std::vector<BaObservation>& obs, const BaWeights& w);
  // The damped reduced system S and its right-hand side (no factorisation).
  void assemble(double lambda);
  // assemble(lambda), factorise, solve: dc (6 per free camera), dp (3 per free point). False if
  // S is not positive definite.
  bool solve(double lambda, Eigen::VectorXd& dc, Eigen::VectorXd& dp);
  // The undamped dense H = [U W; W^T V] and b = [g_c; g_p] (small problems).
  void dense(Eigen::MatrixXd& H, Eigen::VectorXd& b) const;

  [[nodiscard]] const SparseMatrixd& reducedUpper() const noexcept { return S_; }
  [[nodiscard]] const Eigen::VectorXd& reducedRhs() const noexcept { return rhs_; }  // -(g_c - W V^-1 g_p)
  [[nodiscard]] const std::vector<int>& cameras() const noexcept { return camList_; }
  [[nodiscard]] const std::vector<int>& points() const noexcept { return ptList_; }
  [[nodiscard]] int analyses() const noexcept { return factor_.analyses(); }

 private:
  struct Pair {
    int a, b, block;  // edges a, b of one point (camera of a < camera of b), block (cam a, cam b)
  };
  [[nodiscard]] int nc() const noexcept { return static_cast<int>(camList_.size()); }
  [[nodiscard]] int np() const noexcept { return static_cast<int>(ptList_.size()); }

  // Indexing.
  std::vector<int> camVar_, ptVar_;    // cams / pts index -> block index, -1 if fixed
  std::vector<int> camList_, ptList_;  // block index -> cams / pts index
  std::vector<int> act_;               // active observations touching a free variable
  std::vector<int> actEdge_;           // their edge (free camera, free point), or -1
  std::vector<int> edgeCam_;           // edges grouped by point, sorted by camera
  std::vector<int> edgeStart_;         // per free point: its edges [edgeStart_[p], edgeStart_[p+1])
  std::vector<Pair> pairs_;            // per free point: [pairStart_[p], pairStart_[p+1])
  std::vector<int> pairStart_;
  std::vector<int> blockRow_, blockCol_;  // blocks of S: the nc diagonal ones first
  std::vector<int> blockOffset_;          // per block and column k: index of its first value in S_
  const std::vector<PoseGraphEdge>* rel_{nullptr};
  std::vector<int> relBlock_;      // per relative term between two free cameras: its block of S, else -1
  std::vector<Mat6> relCoupling_;  // its (row camera, column camera) block dR^T Info dC
  SparseMatrixd S_;

  // Linearisation and assembly.
  std::vector<Mat6> U_;
  std::vector<Mat3> V_, Vinv_;
  std::vector<char> Vok_;
  std::vector<Mat63> W_, Y_;
  std::vector<Mat6> blocks_;
  Eigen::VectorXd gc_, gp_, rhs_;
  CholmodFactor factor_;
};

}  // namespace explorb::slam
