#include "firmware_app/slam/optim/PoseGraphOptimizer.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "firmware_app/slam/optim/Cholmod.hpp"
#include "firmware_app/slam/optim/Marquardt.hpp"

namespace explorb::slam {
namespace {

constexpr double kMinStep = 1e-12;
constexpr double kMinRelativeDecrease = 1e-10;

// Q of SE(3)'s left Jacobian [Jw 0; Q Jw] (Barfoot 7.86b), w the rotation, v the translation part;
// its three coefficients by their series below theta = 1e-2.
Mat3 leftJacobianQ(const Vec3& w, const Vec3& v) {
  const double t2 = w.squaredNorm(), t = std::sqrt(t2);
  double c1, c2, c3;
  if (t < 1e-2) {
    c1 = 1.0 / 6 - t2 / 120 + t2 * t2 / 5040;
    c2 = 1.0 / 24 - t2 / 720 + t2 * t2 / 40320;
    c3 = 1.0 / 120 - t2 / 2520 + t2 * t2 / 120960;
  } else {
    const double s = std::sin(t), c = std::cos(t), t4 = t2 * t2;
    c1 = (t - s) / (t2 * t);
    c2 = (t2 + 2 * c - 2) / (2 * t4);
    c3 = (2 * t - 3 * s + t * c) / (2 * t4 * t);
  }
  const Mat3 W = hat(w), V = hat(v);
  const Mat3 WV = W * V, VW = V * W, WVW = WV * W, WW = W * W;
  return 0.5 * V + c1 * (WV + VW + WVW) + c2 * (WW * V + V * WW - 3 * WVW) + c3 * (WVW * W + W * WVW);
}

// The Gauss-Newton system of one call: which vertices move, the pattern of H's upper triangle
// (6 x 6 blocks: the free vertices' diagonal ones first, then one per pair of free vertices joined
// by an edge) and where each block's columns start in it.
class PoseGraphSystem {
 public:
  PoseGraphSystem(const std::vector<SE3>& Tcw, const std::vector<char>& fixed,
                  const std::vector<PoseGraphEdge>& edges) {
    const auto n = Tcw.size();
    bool anyFixed = false;
    for (std::size_t v = 0; v < n && v < fixed.size(); ++v) anyFixed = anyFixed || fixed[v] != 0;
    var_.assign(n, -1);
    for (std::size_t v = 0; v < n; ++v) {
      const bool held = (v < fixed.size() && fixed[v] != 0) || (!anyFixed && v == 0);
      if (!held) var_[v] = nf_++;
    }
    for (std::size_t k = 0; k < edges.size(); ++k) {
      const PoseGraphEdge& e = edges[k];
      if (e.i < 0 || e.j < 0 || e.i == e.j || static_cast<std::size_t>(e.i) >= n || static_cast<std::size_t>(e.j) >= n)
        continue;
      valid_.push_back(static_cast<int>(k));
    }
    // Off-diagonal blocks: one per unordered pair of free vertices (duplicate edges share one).
    std::vector<std::pair<int, int>> pairs;
    for (int k : valid_) {
      const int a = var_[static_cast<std::size_t>(edges[static_cast<std::size_t>(k)].i)];
      const int b = var_[static_cast<std::size_t>(edges[static_cast<std::size_t>(k)].j)];
      if (a >= 0 && b >= 0) pairs.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    blockRow_.resize(static_cast<std::size_t>(nf_));
    blockCol_.resize(static_cast<std::size_t>(nf_));
    for (int v = 0; v < nf_; ++v) blockRow_[static_cast<std::size_t>(v)] = blockCol_[static_cast<std::size_t>(v)] = v;
    for (const auto& [a, b] : pairs) {
      blockRow_.push_back(a);
      blockCol_.push_back(b);
    }
    edgeBlock_.assign(valid_.size(), -1);
    for (std::size_t q = 0; q < valid_.size(); ++q) {
      const PoseGraphEdge& e = edges[static_cast<std::size_t>(valid_[q])];
      const int a = var_[static_cast<std::size_t>(e.i)], b = var_[static_cast<std::size_t>(e.j)];
      if (a < 0 || b < 0) continue;
      const auto it = std::lower_bound(pairs.begin(), pairs.end(), std::make_pair(std::min(a, b), std::max(a, b)));
      edgeBlock_[q] = nf_ + static_cast<int>(it - pairs.begin());
    }
    std::vector<Eigen::Triplet<double, int>> t;
    t.reserve(blockRow_.size() * 36);
    for (std::size_t b = 0; b < blockRow_.size(); ++b)
      for (int k = 0; k < 6; ++k)
        for (int r = 0; r < (blockRow_[b] == blockCol_[b] ? k + 1 : 6); ++r)
          t.emplace_back(6 * blockRow_[b] + r, 6 * blockCol_[b] + k, 1.0);
    H_.resize(6 * nf_, 6 * nf_);
    H_.setFromTriplets(t.begin(), t.end());
    H_.makeCompressed();
    blockOffset_.resize(blockRow_.size() * 6);
    for (std::size_t b = 0; b < blockRow_.size(); ++b) {
      for (int k = 0; k < 6; ++k) {
        const int col = 6 * blockCol_[b] + k;
        const int* first = H_.innerIndexPtr() + H_.outerIndexPtr()[col];
        const int* last = H_.innerIndexPtr() + H_.outerIndexPtr()[col + 1];
        blockOffset_[b * 6 + static_cast<std::size_t>(k)] =
            static_cast<int>(std::lower_bound(first, last, 6 * blockRow_[b]) - H_.innerIndexPtr());
      }
    }
    blocks_.resize(blockRow_.size());
  }

  [[nodiscard]] int freeVertices() const { return nf_; }

  // The cost at Tcw, without linearising.
  [[nodiscard]] double chi2(const std::vector<SE3>& Tcw, const std::vector<PoseGraphEdge>& edges) const {
    double sum = 0;
    for (int k : valid_) {
      const PoseGraphEdge& e = edges[static_cast<std::size_t>(k)];
      sum += poseGraphEdgeChi2(Tcw[static_cast<std::size_t>(e.i)], Tcw[static_cast<std::size_t>(e.j)], e);
    }
    return sum;
  }

  // H's blocks and the gradient g = J^T Info e at Tcw; returns the cost.
  double linearize(const std::vector<SE3>& Tcw, const std::vector<PoseGraphEdge>& edges) {
    for (Mat6& b : blocks_) b.setZero();
    g_.setZero(6 * nf_);
    double sum = 0;
    for (std::size_t q = 0; q < valid_.size(); ++q) {
      const PoseGraphEdge& e = edges[static_cast<std::size_t>(valid_[q])];
      const PoseGraphEdgeTerms t =
          poseGraphEdgeTerms(Tcw[static_cast<std::size_t>(e.i)], Tcw[static_cast<std::size_t>(e.j)], e.Tij);
      const Vec6 infoError = e.information * t.error;
      sum += t.error.dot(infoError);
      const int a = var_[static_cast<std::size_t>(e.i)], b = var_[static_cast<std::size_t>(e.j)];
      const Eigen::Matrix<double, 6, 6> AtInfo = t.dI.transpose() * e.information,
                                        BtInfo = t.dJ.transpose() * e.information;
      if (a >= 0) {
        blocks_[static_cast<std::size_t>(a)].noalias() += AtInfo * t.dI;
        g_.segment<6>(6 * a).noalias() += t.dI.transpose() * infoError;
      }
      if (b >= 0) {
        blocks_[static_cast<std::size_t>(b)].noalias() += BtInfo * t.dJ;
        g_.segment<6>(6 * b).noalias() += t.dJ.transpose() * infoError;
      }
      if (edgeBlock_[q] >= 0) {
        Mat6& block = blocks_[static_cast<std::size_t>(edgeBlock_[q])];  // (min, max) of the two free vertices
        if (a < b)
          block.noalias() += AtInfo * t.dJ;
        else
          block.noalias() += BtInfo * t.dI;
      }
    }
    return sum;
  }

  // dx = -(H + damping)^-1 g; false if the damped system is not positive definite.
  bool solve(double lambda, Eigen::VectorXd& dx) {
    double* x = H_.valuePtr();
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      const bool diagonal = blockRow_[b] == blockCol_[b];
      for (int k = 0; k < 6; ++k) {
        double* col = x + blockOffset_[b * 6 + static_cast<std::size_t>(k)];
        for (int r = 0; r < (diagonal ? k + 1 : 6); ++r) col[r] = blocks_[b](r, k);
        if (diagonal) col[k] += lambda * std::max(blocks_[b](k, k), marquardt::kMinDiagonal);
      }
    }
    const Eigen::VectorXd rhs = -g_;
    return factor_.factorize(H_) && factor_.solve(rhs, dx) && dx.allFinite();
  }

  // Tcw with the step applied to its free vertices.
  void apply(const std::vector<SE3>& Tcw, const Eigen::VectorXd& dx, std::vector<SE3>& out) const {
    out = Tcw;
    for (std::size_t v = 0; v < Tcw.size(); ++v)
      if (var_[v] >= 0) out[v] = leftUpdate(dx.segment<6>(6 * var_[v]), Tcw[v]);
  }

 private:
  std::vector<int> var_;                  // per vertex: its block, or -1 if held
  int nf_{0};                             // free vertices
  std::vector<int> valid_;                // the edges used
  std::vector<int> edgeBlock_;            // per valid edge: its off-diagonal block, or -1
  std::vector<int> blockRow_, blockCol_;  // per block, in free-vertex indices
  std::vector<int> blockOffset_;          // per block column: where it starts in H_'s values
  std::vector<Mat6> blocks_;
  Eigen::VectorXd g_;
  SparseMatrixd H_;
  CholmodFactor factor_;
};

}  // namespace

Mat6 leftJacobianInverseSE3(const Vec6& xi) {
  const Vec3 w = xi.head<3>(), v = xi.tail<3>();
  const Mat3 Jinv = leftJacobianInverseSO3(w);
  Mat6 M = Mat6::Zero();
  M.topLeftCorner<3, 3>() = Jinv;
  M.bottomRightCorner<3, 3>() = Jinv;
  M.bottomLeftCorner<3, 3>() = -Jinv * leftJacobianQ(w, v) * Jinv;
  return M;
}

double poseGraphEdgeChi2(const SE3& Tcw_i, const SE3& Tcw_j, const PoseGraphEdge& e) {
  const Vec6 r = logSE3(e.Tij.inverse() * Tcw_i * Tcw_j.inverse());
  return r.dot(e.information * r);
}

PoseGraphEdgeTerms poseGraphEdgeTerms(const SE3& Tcw_i, const SE3& Tcw_j, const SE3& Tij) {
  const SE3 TijInv = Tij.inverse();
  const SE3 E = TijInv * Tcw_i * Tcw_j.inverse();
  PoseGraphEdgeTerms t;
  t.error = logSE3(E);
  const Mat6 Jinv = leftJacobianInverseSE3(t.error);
  // T_i <- exp(d) T_i: E <- Ad(T_ij^-1) d applied on the left of E; T_j <- exp(d) T_j: E <- E exp(-d) = exp(-Ad(E) d)
  // E.
  t.dI = Jinv * adjointSE3(TijInv);
  t.dJ = -Jinv * adjointSE3(E);
  return t;
}

PoseGraphReport optimizePoseGraph(std::vector<SE3>& Tcw, const std::vector<char>& fixed,
                                  const std::vector<PoseGraphEdge>& edges, const PoseGraphOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphReport rep;
  PoseGraphSystem sys(Tcw, fixed, edges);
  double chi2 = rep.initialChi2 = sys.linearize(Tcw, edges);
  double lambda = o.initialLambda;
  std::vector<SE3> trial;
  Eigen::VectorXd dx;
  if (sys.freeVertices() == 0 || chi2 == 0) rep.converged = true;
  while (!rep.converged && rep.iterations < o.iterations) {
    ++rep.iterations;
    bool accepted = false;
    const double before = chi2;
    for (int tries = 0; tries < marquardt::kMaxTries && !accepted && !rep.converged; ++tries) {
      if (sys.solve(lambda, dx)) {
        if (dx.lpNorm<Eigen::Infinity>() < kMinStep) {
          rep.converged = true;
          break;
        }
        sys.apply(Tcw, dx, trial);
        const double c = sys.chi2(trial, edges);
        if (c < chi2) {
          std::swap(Tcw, trial);
          chi2 = c;
          lambda = std::max(lambda / 10, 1e-15);
          accepted = true;
          break;
        }
      }
      lambda *= 10;
    }
    if (!accepted) rep.converged = true;  // no damped step lowers the cost (or the step is nil)
    if (rep.converged) break;
    if (before - chi2 <= kMinRelativeDecrease * before) rep.converged = true;
    if (!rep.converged && rep.iterations < o.iterations) chi2 = sys.linearize(Tcw, edges);
  }
  rep.finalChi2 = chi2;
  rep.millis = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace explorb::slam
