#pragma once
// The number of spanning trees of a weighted graph and the paper's utility (SPEC section 5).
// Matrix-tree theorem: t(G) = det of the weighted Laplacian with one vertex's row and column removed;
// computed in log space from a sparse Cholesky factor (CHOLMOD), so thousands of vertices neither
// overflow nor need a dense determinant. D-opt(L) = (|V| t(G))^(1/|V|).
//
// BaseGraph serves the decision step, which scores many candidate graphs that share one base: the
// base's reduced Laplacian is factorised once; a candidate adds a short branch of new vertices with
// edges among them and into old vertices, and is scored by block elimination of the branch with a
// low-rank correction for the old vertices it touches (matrix determinant lemma), at the cost of one
// sparse solve per touched old vertex instead of a new factorisation.
#include <memory>
#include <span>
#include <vector>

namespace explorb::decision {

struct WeightedEdge {
  int a{0}, b{0};
  double w{0};  // > 0
};

// log t(G) for vertices 0..n-1, with vertex `removed` taken out of the Laplacian (any vertex gives
// the same value); -infinity when the graph is not connected (or a weight is not positive).
[[nodiscard]] double logSpanningTrees(int n, std::span<const WeightedEdge> edges, int removed = 0);

// log D-opt(L) = (log |V| + log t(G)) / |V|; D-opt itself is exp() of it.
[[nodiscard]] double logDOptimality(int n, double logTrees);

class BaseGraph {
 public:
  BaseGraph();
  ~BaseGraph();
  BaseGraph(BaseGraph&&) noexcept;
  BaseGraph& operator=(BaseGraph&&) noexcept;

  // Factorises the base (vertices 0..n-1, vertex 0 removed); false when it is not connected.
  bool factorize(int n, std::span<const WeightedEdge> edges);
  [[nodiscard]] int vertices() const noexcept { return n_; }
  [[nodiscard]] double logTrees() const noexcept { return logTrees_; }

  // log t of the base plus `k` new vertices n..n+k-1 and `edges`, each with at least one endpoint
  // among the new vertices. Equal to logSpanningTrees() of the whole graph (within rounding);
  // -infinity when a new vertex is left unconnected.
  [[nodiscard]] double logTreesWith(int k, std::span<const WeightedEdge> edges) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int n_{0};
  double logTrees_{0};
};

}  // namespace explorb::decision
