#include "firmware_app/slam/optim/BaSystem.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "firmware_app/slam/optim/Marquardt.hpp"

namespace explorb::slam {
namespace {

bool validCamera(int i, size_t ncams) { return i >= 0 && static_cast<size_t>(i) < ncams; }

// Marquardt: H_ii += lambda * max(H_ii, marquardt::kMinDiagonal).
template <typename M>
void damp(M& H, double lambda) {
  for (int i = 0; i < H.rows(); ++i) H(i, i) += lambda * std::max(H(i, i), marquardt::kMinDiagonal);
}

}  // namespace

void BaSystem::setup(const std::vector<BaCamera>& cams, const std::vector<BaPoint>& pts,
                     const std::vector<BaObservation>& obs, const std::vector<char>& active, int gaugeCamera,
                     const std::vector<PoseGraphEdge>* relative) {
  rel_ = relative;
  camVar_.assign(cams.size(), -1);
  ptVar_.assign(pts.size(), -1);
  camList_.clear();
  ptList_.clear();
  for (size_t i = 0; i < cams.size(); ++i) {
    if (cams[i].fixed || static_cast<int>(i) == gaugeCamera) continue;
    camVar_[i] = static_cast<int>(camList_.size());
    camList_.push_back(static_cast<int>(i));
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].fixed) continue;
    ptVar_[i] = static_cast<int>(ptList_.size());
    ptList_.push_back(static_cast<int>(i));
  }

  // Active observations and the unique (point, camera) edges among the free ones.
  act_.clear();
  std::vector<std::pair<int, int>> pc;  // (free point, free camera)
  for (size_t k = 0; k < obs.size(); ++k) {
    if (!active[k]) continue;
    const int c = camVar_[obs[k].camera], p = ptVar_[obs[k].point];
    if (c < 0 && p < 0) continue;
    act_.push_back(static_cast<int>(k));
    if (c >= 0 && p >= 0) pc.emplace_back(p, c);
  }
  std::sort(pc.begin(), pc.end());
  pc.erase(std::unique(pc.begin(), pc.end()), pc.end());
  edgeCam_.resize(pc.size());
  edgeStart_.assign(static_cast<size_t>(np()) + 1, 0);
  for (size_t e = 0; e < pc.size(); ++e) {
    edgeCam_[e] = pc[e].second;
    ++edgeStart_[static_cast<size_t>(pc[e].first) + 1];
  }
  for (int p = 0; p < np(); ++p) edgeStart_[p + 1] += edgeStart_[p];
  actEdge_.assign(act_.size(), -1);
  for (size_t a = 0; a < act_.size(); ++a) {
    const BaObservation& o = obs[static_cast<size_t>(act_[a])];
    const int c = camVar_[o.camera], p = ptVar_[o.point];
    if (c < 0 || p < 0) continue;
    const auto first = edgeCam_.begin() + edgeStart_[p], last = edgeCam_.begin() + edgeStart_[p + 1];
    actEdge_[a] = static_cast<int>(std::lower_bound(first, last, c) - edgeCam_.begin());
  }

  // Blocks of S: the diagonal ones, then one per pair of free cameras sharing a free point.
  blockRow_.resize(static_cast<size_t>(nc()));
  blockCol_.resize(static_cast<size_t>(nc()));
  for (int i = 0; i < nc(); ++i) blockRow_[i] = blockCol_[i] = i;
  std::unordered_map<long long, int> blockOf;
  pairs_.clear();
  pairStart_.assign(static_cast<size_t>(np()) + 1, 0);
  for (int p = 0; p < np(); ++p) {
    for (int a = edgeStart_[p]; a < edgeStart_[p + 1]; ++a) {
      for (int b = a + 1; b < edgeStart_[p + 1]; ++b) {
        const long long key = static_cast<long long>(edgeCam_[a]) * nc() + edgeCam_[b];
        auto [it, inserted] = blockOf.try_emplace(key, static_cast<int>(blockRow_.size()));
        if (inserted) {
          blockRow_.push_back(edgeCam_[a]);
          blockCol_.push_back(edgeCam_[b]);
        }
        pairs_.push_back({a, b, it->second});
      }
    }
    pairStart_[p + 1] = static_cast<int>(pairs_.size());
  }
  relBlock_.assign(rel_ != nullptr ? rel_->size() : 0, -1);
  for (size_t r = 0; r < relBlock_.size(); ++r) {
    const PoseGraphEdge& e = (*rel_)[r];
    const int ci = validCamera(e.i, cams.size()) ? camVar_[static_cast<size_t>(e.i)] : -1;
    const int cj = validCamera(e.j, cams.size()) ? camVar_[static_cast<size_t>(e.j)] : -1;
    if (ci < 0 || cj < 0 || ci == cj) continue;
    const long long key = static_cast<long long>(std::min(ci, cj)) * nc() + std::max(ci, cj);
    auto [it, inserted] = blockOf.try_emplace(key, static_cast<int>(blockRow_.size()));
    if (inserted) {
      blockRow_.push_back(std::min(ci, cj));
      blockCol_.push_back(std::max(ci, cj));
    }
    relBlock_[r] = it->second;
  }
  relCoupling_.resize(relBlock_.size());

  // The CSC pattern of S's upper triangle and where each block's columns start in it.
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(blockRow_.size() * 36);
  for (size_t b = 0; b < blockRow_.size(); ++b)
    for (int k = 0; k < 6; ++k)
      for (int r = 0; r < (blockRow_[b] == blockCol_[b] ? k + 1 : 6); ++r)
        t.emplace_back(6 * blockRow_[b] + r, 6 * blockCol_[b] + k, 1.0);
  S_.resize(6 * nc(), 6 * nc());
  S_.setFromTriplets(t.begin(), t.end());
  S_.makeCompressed();
  blockOffset_.resize(blockRow_.size() * 6);
  for (size_t b = 0; b < blockRow_.size(); ++b) {
    for (int k = 0; k < 6; ++k) {
      const int col = 6 * blockCol_[b] + k;
      const int* first = S_.innerIndexPtr() + S_.outerIndexPtr()[col];
      const int* last = S_.innerIndexPtr() + S_.outerIndexPtr()[col + 1];
      blockOffset_[b * 6 + static_cast<size_t>(k)] =
          static_cast<int>(std::lower_bound(first, last, 6 * blockRow_[b]) - S_.innerIndexPtr());
    }
  }

  U_.resize(static_cast<size_t>(nc()));
  V_.resize(static_cast<size_t>(np()));
  Vinv_.resize(static_cast<size_t>(np()));
  Vok_.resize(static_cast<size_t>(np()));
  W_.resize(edgeCam_.size());
  Y_.resize(edgeCam_.size());
  blocks_.resize(blockRow_.size());
}

int BaSystem::linearize(const RgbdCamera& cam, const std::vector<SE3>& Tcw, const std::vector<Vec3>& Xw,
                        const std::vector<BaObservation>& obs, const BaWeights& w) {
  for (Mat6& u : U_) u.setZero();
  for (Mat3& v : V_) v.setZero();
  for (Mat63& x : W_) x.setZero();
  gc_.setZero(6 * nc());
  gp_.setZero(3 * np());
  int used = 0;
  for (size_t a = 0; a < act_.size(); ++a) {
    const BaObservation& o = obs[static_cast<size_t>(act_[a])];
    const ReprojectionTerms t =
        reprojection(cam, Tcw[static_cast<size_t>(o.camera)], Xw[static_cast<size_t>(o.point)], o.obs);
    if (!t.inFront) continue;
    ++used;
    const double e2 = t.residual.squaredNorm() * o.obs.information;
    const double delta2 = o.obs.stereo ? w.chi2Stereo : w.chi2Mono;
    const double weight = o.obs.information * (w.robust && e2 > delta2 ? std::sqrt(delta2 / e2) : 1.0);
    const int c = camVar_[o.camera], p = ptVar_[o.point];
    if (c >= 0) {
      U_[c].noalias() += weight * t.dPose.transpose() * t.dPose;
      gc_.segment<6>(6 * c).noalias() += weight * t.dPose.transpose() * t.residual;
    }
    if (p >= 0) {
      V_[p].noalias() += weight * t.dPoint.transpose() * t.dPoint;
      gp_.segment<3>(3 * p).noalias() += weight * t.dPoint.transpose() * t.residual;
    }
    if (actEdge_[a] >= 0) W_[actEdge_[a]].noalias() += weight * t.dPose.transpose() * t.dPoint;
  }
  for (size_t r = 0; r < relBlock_.size(); ++r) {
    const PoseGraphEdge& e = (*rel_)[r];
    if (!validCamera(e.i, Tcw.size()) || !validCamera(e.j, Tcw.size()) || e.i == e.j) continue;
    const PoseGraphEdgeTerms t =
        poseGraphEdgeTerms(Tcw[static_cast<size_t>(e.i)], Tcw[static_cast<size_t>(e.j)], e.Tij);
    const int ci = camVar_[static_cast<size_t>(e.i)], cj = camVar_[static_cast<size_t>(e.j)];
    if (ci >= 0) {
      U_[ci].noalias() += t.dI.transpose() * e.information * t.dI;
      gc_.segment<6>(6 * ci).noalias() += t.dI.transpose() * e.information * t.error;
    }
    if (cj >= 0) {
      U_[cj].noalias() += t.dJ.transpose() * e.information * t.dJ;
      gc_.segment<6>(6 * cj).noalias() += t.dJ.transpose() * e.information * t.error;
    }
    if (relBlock_[r] >= 0) {  // the block (row, column) = (smaller, larger) free index
      relCoupling_[r].noalias() =
          ci < cj ? Mat6(t.dI.transpose() * e.information * t.dJ) : Mat6(t.dJ.transpose() * e.information * t.dI);
    }
  }
  return used;
}

void BaSystem::assemble(double lambda) {
  for (int i = 0; i < nc(); ++i) {
    blocks_[i] = U_[i];
    damp(blocks_[i], lambda);
  }
  for (size_t b = static_cast<size_t>(nc()); b < blocks_.size(); ++b) blocks_[b].setZero();
  rhs_ = -gc_;
  for (int p = 0; p < np(); ++p) {
    Mat3 V = V_[p];
    damp(V, lambda);
    const Eigen::LLT<Mat3> llt(V);
    Vok_[p] = llt.info() == Eigen::Success;
    if (!Vok_[p]) continue;
    Vinv_[p] = llt.solve(Mat3::Identity());
    const Vec3 gp = gp_.segment<3>(3 * p);
    for (int e = edgeStart_[p]; e < edgeStart_[p + 1]; ++e) {
      Y_[e].noalias() = W_[e] * Vinv_[p];
      rhs_.segment<6>(6 * edgeCam_[e]).noalias() += Y_[e] * gp;
      blocks_[edgeCam_[e]].noalias() -= Y_[e] * W_[e].transpose();
    }
    for (int q = pairStart_[p]; q < pairStart_[p + 1]; ++q) {
      const Pair& pr = pairs_[q];
      blocks_[pr.block].noalias() -= Y_[pr.a] * W_[pr.b].transpose();
    }
  }
  for (size_t r = 0; r < relBlock_.size(); ++r) {
    if (relBlock_[r] >= 0) blocks_[static_cast<size_t>(relBlock_[r])] += relCoupling_[r];
  }
  double* x = S_.valuePtr();
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const bool diagonal = blockRow_[b] == blockCol_[b];
    for (int k = 0; k < 6; ++k) {
      double* col = x + blockOffset_[b * 6 + static_cast<size_t>(k)];
      for (int r = 0; r < (diagonal ? k + 1 : 6); ++r) col[r] = blocks_[b](r, k);
    }
  }
}

bool BaSystem::solve(double lambda, Eigen::VectorXd& dc, Eigen::VectorXd& dp) {
  assemble(lambda);
  dc.setZero(6 * nc());
  if (nc() > 0 && (!factor_.factorize(S_) || !factor_.solve(rhs_, dc))) return false;
  if (!dc.allFinite()) return false;
  dp.setZero(3 * np());
  for (int p = 0; p < np(); ++p) {
    if (!Vok_[p]) continue;
    Vec3 r = -gp_.segment<3>(3 * p);
    for (int e = edgeStart_[p]; e < edgeStart_[p + 1]; ++e)
      r.noalias() -= W_[e].transpose() * dc.segment<6>(6 * edgeCam_[e]);
    dp.segment<3>(3 * p).noalias() = Vinv_[p] * r;
  }
  return dp.allFinite();
}

void BaSystem::dense(Eigen::MatrixXd& H, Eigen::VectorXd& b) const {
  const int n = 6 * nc() + 3 * np();
  H.setZero(n, n);
  b.resize(n);
  b << gc_, gp_;
  for (int i = 0; i < nc(); ++i) H.block<6, 6>(6 * i, 6 * i) = U_[i];
  for (int p = 0; p < np(); ++p) {
    const int pp = 6 * nc() + 3 * p;
    H.block<3, 3>(pp, pp) = V_[p];
    for (int e = edgeStart_[p]; e < edgeStart_[p + 1]; ++e) {
      H.block<6, 3>(6 * edgeCam_[e], pp) = W_[e];
      H.block<3, 6>(pp, 6 * edgeCam_[e]) = W_[e].transpose();
    }
  }
  for (size_t r = 0; r < relBlock_.size(); ++r) {
    if (relBlock_[r] < 0) continue;
    const int row = blockRow_[static_cast<size_t>(relBlock_[r])], col = blockCol_[static_cast<size_t>(relBlock_[r])];
    H.block<6, 6>(6 * row, 6 * col) += relCoupling_[r];
    H.block<6, 6>(6 * col, 6 * row) += relCoupling_[r].transpose();
  }
}

}  // namespace explorb::slam
