#include "firmware_app/decision/DOptimality.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware_app/slam/optim/Cholmod.hpp"

namespace explorb::decision {
namespace {

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

// The Laplacian of vertices 0..n-1 without vertex `removed`, upper triangle, compressed.
bool reducedLaplacian(int n, std::span<const WeightedEdge> edges, int removed, slam::SparseMatrixd& L) {
  auto row = [removed](int v) { return v < removed ? v : v - 1; };
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(edges.size() * 3 + static_cast<std::size_t>(n));
  std::vector<double> degree(static_cast<std::size_t>(n), 0.0);
  for (const WeightedEdge& e : edges) {
    if (!(e.w > 0) || !std::isfinite(e.w) || e.a == e.b || e.a < 0 || e.b < 0 || e.a >= n || e.b >= n) return false;
    degree[static_cast<std::size_t>(e.a)] += e.w;
    degree[static_cast<std::size_t>(e.b)] += e.w;
    if (e.a == removed || e.b == removed) continue;
    const int i = row(e.a), j = row(e.b);
    t.emplace_back(std::min(i, j), std::max(i, j), -e.w);
  }
  for (int v = 0; v < n; ++v) {
    if (v != removed) t.emplace_back(row(v), row(v), degree[static_cast<std::size_t>(v)]);
  }
  L.resize(n - 1, n - 1);
  L.setFromTriplets(t.begin(), t.end());  // parallel edges add up
  L.makeCompressed();
  return true;
}

}  // namespace

double logSpanningTrees(int n, std::span<const WeightedEdge> edges, int removed) {
  if (n <= 1) return 0;  // one vertex: one (empty) spanning tree
  if (removed < 0 || removed >= n) return kMinusInf;
  slam::SparseMatrixd L;
  if (!reducedLaplacian(n, edges, removed, L)) return kMinusInf;
  slam::CholmodFactor f;
  return f.factorize(L) ? f.logDeterminant() : kMinusInf;  // not positive definite: disconnected
}

double logDOptimality(int n, double logTrees) {
  return n > 0 ? (std::log(static_cast<double>(n)) + logTrees) / n : kMinusInf;
}

struct BaseGraph::Impl {
  slam::CholmodFactor factor;
};

BaseGraph::BaseGraph() : impl_(std::make_unique<Impl>()) {}
BaseGraph::~BaseGraph() = default;
BaseGraph::BaseGraph(BaseGraph&&) noexcept = default;
BaseGraph& BaseGraph::operator=(BaseGraph&&) noexcept = default;

bool BaseGraph::factorize(int n, std::span<const WeightedEdge> edges) {
  n_ = n;
  logTrees_ = kMinusInf;
  if (n <= 1) {
    logTrees_ = n == 1 ? 0 : kMinusInf;
    return n == 1;
  }
  slam::SparseMatrixd L;
  if (!reducedLaplacian(n, edges, 0, L) || !impl_->factor.factorize(L)) return false;
  logTrees_ = impl_->factor.logDeterminant();
  return true;
}

// The whole reduced Laplacian (vertex 0 out) of base + branch is [[Lb + D, -B], [-B^T, Ln]], with D
// the new edges' weights on the diagonal of the old vertices they touch (the set U, m of them),
// B = U C their weights per new vertex and Ln the branch's own Laplacian block (degrees counting
// every new edge). Block elimination and the determinant lemma give
//   log det = log det Lb + log det(I + W S) + log det(Ln - C^T S (I + W S)^-1 C),
// with S = U^T Lb^-1 U (m solves with the base factor) and W = diag(D on U).
double BaseGraph::logTreesWith(int k, std::span<const WeightedEdge> edges) const {
  if (!std::isfinite(logTrees_) || k < 0) return kMinusInf;
  if (k == 0) return logTrees_;
  const int n = n_;
  std::vector<int> touched;  // old vertices other than 0 that new edges reach
  for (const WeightedEdge& e : edges) {
    if (!(e.w > 0) || !std::isfinite(e.w) || e.a == e.b) return kMinusInf;
    const bool aNew = e.a >= n, bNew = e.b >= n;
    if ((!aNew && !bNew) || std::max(e.a, e.b) >= n + k || std::min(e.a, e.b) < 0) return kMinusInf;
    const int old = aNew ? (bNew ? -1 : e.b) : e.a;
    if (old > 0 && std::find(touched.begin(), touched.end(), old) == touched.end()) touched.push_back(old);
  }
  const auto m = static_cast<Eigen::Index>(touched.size());
  auto slot = [&](int v) {
    return static_cast<Eigen::Index>(std::find(touched.begin(), touched.end(), v) - touched.begin());
  };
  Eigen::MatrixXd Ln = Eigen::MatrixXd::Zero(k, k), C = Eigen::MatrixXd::Zero(m, k);
  Eigen::VectorXd W = Eigen::VectorXd::Zero(m);
  for (const WeightedEdge& e : edges) {
    const bool aNew = e.a >= n, bNew = e.b >= n;
    if (aNew && bNew) {
      const int i = e.a - n, j = e.b - n;
      Ln(i, i) += e.w;
      Ln(j, j) += e.w;
      Ln(i, j) -= e.w;
      Ln(j, i) -= e.w;
      continue;
    }
    const int nv = (aNew ? e.a : e.b) - n, old = aNew ? e.b : e.a;
    Ln(nv, nv) += e.w;
    if (old == 0) continue;  // the removed vertex: only the new vertex's degree
    const Eigen::Index s = slot(old);
    W(s) += e.w;
    C(s, nv) += e.w;
  }
  double logDet = logTrees_;
  Eigen::MatrixXd schur = Ln;
  if (m > 0) {
    Eigen::MatrixXd S(m, m);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n - 1), x;
    for (Eigen::Index c = 0; c < m; ++c) {
      rhs.setZero();
      rhs(touched[static_cast<std::size_t>(c)] - 1) = 1;
      if (!impl_->factor.solve(rhs, x)) return kMinusInf;
      for (Eigen::Index r = 0; r < m; ++r) S(r, c) = x(touched[static_cast<std::size_t>(r)] - 1);
    }
    S = 0.5 * (S + S.transpose());
    const Eigen::MatrixXd IWS = Eigen::MatrixXd::Identity(m, m) + W.asDiagonal() * S;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(IWS);
    const double detIWS = lu.determinant();
    if (!(detIWS > 0)) return kMinusInf;
    logDet += std::log(detIWS);
    schur -= C.transpose() * (S * lu.solve(C));  // S (I + W S)^-1 = (I + S W)^-1 S, symmetric
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (schur + schur.transpose()));
  if (llt.info() != Eigen::Success) return kMinusInf;
  logDet += 2 * llt.matrixLLT().diagonal().array().log().sum();
  return logDet;
}

}  // namespace explorb::decision
