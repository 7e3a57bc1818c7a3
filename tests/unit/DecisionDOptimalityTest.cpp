// The weighted number of spanning trees (issue 8): the matrix-tree theorem against a brute-force
// sum over every spanning tree of small random graphs, invariance to the removed vertex, a dense
// determinant where one is representable, no overflow at thousands of vertices, and the
// incremental evaluation of candidate branches against a full factorisation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "drivers/formats/PoseGraph.hpp"
#include "firmware_app/decision/DOptimality.hpp"

namespace explorb::decision {
namespace {

using formats::dOptimality;
using formats::Mat6;

int find(std::vector<int>& parent, int v) {
  while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)];
  return v;
}

// Sum over every spanning tree of the product of its weights (subsets of n-1 edges that connect).
double bruteForceTrees(int n, const std::vector<WeightedEdge>& edges) {
  const auto m = static_cast<int>(edges.size());
  double total = 0;
  for (unsigned mask = 0; mask < (1U << m); ++mask) {
    if (__builtin_popcount(mask) != n - 1) continue;
    std::vector<int> parent(static_cast<std::size_t>(n));
    std::iota(parent.begin(), parent.end(), 0);
    double product = 1;
    bool tree = true;
    for (int e = 0; e < m && tree; ++e) {
      if ((mask & (1U << e)) == 0) continue;
      const int a = find(parent, edges[static_cast<std::size_t>(e)].a),
                b = find(parent, edges[static_cast<std::size_t>(e)].b);
      tree = a != b;
      parent[static_cast<std::size_t>(a)] = b;
      product *= edges[static_cast<std::size_t>(e)].w;
    }
    if (tree) total += product;
  }
  return total;
}

std::vector<WeightedEdge> randomConnected(int n, int extra, std::mt19937& rng) {
  std::uniform_real_distribution<double> w(0.2, 5.0);
  std::vector<WeightedEdge> edges;
  for (int v = 1; v < n; ++v) edges.push_back({std::uniform_int_distribution<int>(0, v - 1)(rng), v, w(rng)});
  std::uniform_int_distribution<int> vertex(0, n - 1);
  for (int e = 0; e < extra; ++e) {
    const int a = vertex(rng), b = vertex(rng);
    if (a != b) edges.push_back({a, b, w(rng)});
  }
  return edges;
}

Eigen::MatrixXd denseLaplacian(int n, const std::vector<WeightedEdge>& edges) {
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (const WeightedEdge& e : edges) {
    L(e.a, e.a) += e.w;
    L(e.b, e.b) += e.w;
    L(e.a, e.b) -= e.w;
    L(e.b, e.a) -= e.w;
  }
  return L;
}

TEST(SpanningTrees, MatrixTreeTheoremAgainstEveryTree) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 5;  // 2..6 vertices
    const std::vector<WeightedEdge> edges = randomConnected(n, 2 + trial % 5, rng);
    const double brute = bruteForceTrees(n, edges);
    for (int removed = 0; removed < n; ++removed) {
      EXPECT_NEAR(logSpanningTrees(n, edges, removed), std::log(brute), 1e-10 * std::fabs(std::log(brute)) + 1e-12)
          << "trial " << trial << ", vertex " << removed << " removed";
    }
  }
}

TEST(SpanningTrees, EqualsADenseDeterminantAndNeverOverflows) {
  std::mt19937 rng(9);
  const std::vector<WeightedEdge> edges = randomConnected(200, 100, rng);
  const Eigen::MatrixXd L = denseLaplacian(200, edges).bottomRightCorner(199, 199);
  EXPECT_NEAR(logSpanningTrees(200, edges), std::log(L.determinant()), 1e-9 * std::fabs(std::log(L.determinant())));
  // A 5000-vertex chain with weight 1e3 per edge: t = 1e3^4999, far beyond a double.
  std::vector<WeightedEdge> chain;
  for (int v = 1; v < 5000; ++v) chain.push_back({v - 1, v, 1e3});
  EXPECT_NEAR(logSpanningTrees(5000, chain), 4999 * std::log(1e3), 1e-9 * 4999 * std::log(1e3));
}

TEST(SpanningTrees, DisconnectedOrBadWeightsHaveNone) {
  const std::vector<WeightedEdge> split{{0, 1, 1}, {2, 3, 1}};
  EXPECT_EQ(logSpanningTrees(4, split), -std::numeric_limits<double>::infinity());
  const std::vector<WeightedEdge> negative{{0, 1, -1}};
  EXPECT_EQ(logSpanningTrees(2, negative), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(logSpanningTrees(1, {}), 0.0) << "one vertex: one spanning tree";
  const std::vector<WeightedEdge> parallel{{0, 1, 1}, {1, 0, 2}};
  EXPECT_NEAR(logSpanningTrees(2, parallel), std::log(3.0), 1e-12) << "parallel edges add up";
}

TEST(SpanningTrees, DOptimalityIsTheNthRootOfNTimesTheTrees) {
  const std::vector<WeightedEdge> cycle{{0, 1, 2}, {1, 2, 2}, {2, 3, 2}, {3, 0, 2}};  // t = 4 * 2^3
  const double logT = logSpanningTrees(4, cycle);
  EXPECT_NEAR(std::exp(logT), 32, 1e-9);
  EXPECT_NEAR(std::exp(logDOptimality(4, logT)), std::pow(4 * 32.0, 0.25), 1e-9);
}

TEST(EdgeWeight, IsTheGeometricMeanOfTheEigenvalues) {
  Mat6 I = Mat6::Zero();
  I.diagonal() << 1, 2, 4, 8, 16, 32;
  EXPECT_NEAR(dOptimality(I), std::pow(1.0 * 2 * 4 * 8 * 16 * 32, 1.0 / 6), 1e-9);
  Mat6 R = Eigen::Matrix<double, 6, 6>::Random();
  const Mat6 rotated = R.householderQr().householderQ() * I * R.householderQr().householderQ().transpose();
  EXPECT_NEAR(dOptimality(rotated), dOptimality(I), 1e-9) << "invariant to the frame";
  Mat6 skewed = I;
  skewed(0, 5) = 3;  // an unsymmetric block: its symmetric part decides
  EXPECT_NEAR(dOptimality(skewed), dOptimality(0.5 * (skewed + skewed.transpose()).eval()), 1e-12);
  I(3, 3) = 0;
  EXPECT_EQ(dOptimality(I), 0.0) << "a direction it says nothing about: no weight";
}

TEST(BaseGraph, CandidateBranchesEqualAFullFactorisation) {
  std::mt19937 rng(11);
  const int n = 300;
  std::vector<WeightedEdge> base;
  for (int v = 1; v < n; ++v) base.push_back({v - 1, v, static_cast<double>(1 + v % 7)});  // a trajectory: a chain
  std::uniform_int_distribution<int> old(0, n - 1);
  for (int loop = 0; loop < 20; ++loop) base.push_back({old(rng), old(rng), 0.5});
  base.erase(std::remove_if(base.begin(), base.end(), [](const WeightedEdge& e) { return e.a == e.b; }), base.end());
  BaseGraph g;
  ASSERT_TRUE(g.factorize(n, base));
  EXPECT_NEAR(g.logTrees(), logSpanningTrees(n, base), 1e-9 * std::fabs(g.logTrees()));
  std::uniform_real_distribution<double> w(0.1, 10);
  for (int trial = 0; trial < 60; ++trial) {
    const int k = 1 + trial % 8;
    std::vector<WeightedEdge> branch{{n - 1 - trial % 3, n, w(rng)}};          // attached near the end
    for (int i = 1; i < k; ++i) branch.push_back({n + i - 1, n + i, w(rng)});  // odometry along the branch
    const int loops = trial % 4;  // loop closures into old vertices, vertex 0 among them sometimes
    for (int l = 0; l < loops; ++l) branch.push_back({n + l % k, trial % 5 == 0 ? 0 : old(rng), w(rng)});
    std::vector<WeightedEdge> all = base;
    all.insert(all.end(), branch.begin(), branch.end());
    const double full = logSpanningTrees(n + k, all);
    EXPECT_NEAR(g.logTreesWith(k, branch), full, 1e-9 * std::fabs(full))
        << "trial " << trial << ": " << k << " new, " << loops << " loops";
  }
  const std::vector<WeightedEdge> dangling{{n - 1, n, 1}};  // vertex n + 1 has no edge
  EXPECT_EQ(g.logTreesWith(2, dangling), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace explorb::decision
