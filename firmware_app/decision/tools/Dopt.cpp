// explorb-dopt: the paper's utility of a pose graph read from a g2o file (SE3:QUAT records).
//   explorb-dopt FILE.g2o [--json] [--all]
// Edges are weighted by the D-optimality of their information (the reader's weight); t(G) is the
// weighted number of spanning trees (sparse, any size) and D-opt(L) = (|V| t(G))^(1/|V|) (paper,
// eq. dopt_graph). --all adds the other two classic criteria of the same Kiefer family on the
// information side, for the weighted Laplacian L anchored at the first vertex (|V|-1 rows, a
// dense eigendecomposition, hence the size limit):
//   A-opt = ((1/(|V|-1)) trace(L^-1))^-1   (p = -1: the harmonic mean of L's eigenvalues)
//   E-opt = lambda_min(L)                    (p = -inf)
// A disconnected graph has t(G) = 0: log t is -inf (printed "-inf", JSON null), D-, A- and E-opt 0.
#include <Eigen/Eigenvalues>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "drivers/formats/CommandLine.hpp"
#include "drivers/formats/G2o.hpp"
#include "firmware_app/decision/DOptimality.hpp"

namespace {

using namespace explorb::decision;  // NOLINT(google-build-using-namespace)
using namespace explorb::formats;   // NOLINT(google-build-using-namespace)

constexpr int kMaxDenseVertices = 3000;  // --all: an (n-1)^2 matrix of 72 MB and O(n^3), some 10 s

const char* kUsage =
    "usage: explorb-dopt FILE.g2o [--json] [--all]\n"
    "  Reads a pose graph in g2o's format (VERTEX_SE3:QUAT and EDGE_SE3:QUAT records only), weights\n"
    "  each edge by the D-optimality of its information, and prints the numbers of vertices and\n"
    "  edges, log t(G) (the weighted number of spanning trees, the first vertex anchored) and the\n"
    "  paper's D-opt = (|V| t(G))^(1/|V|).\n"
    "  --all: also A-opt = (|V|-1) / trace(L^-1) and E-opt = the smallest eigenvalue of L, L the\n"
    "  weighted Laplacian without the first vertex (dense: at most 3000 vertices).\n"
    "  --json: one JSON object instead of \"key: value\" lines (log t of a disconnected graph: null).\n"
    "Exit codes: 0 ok, 1 the file could not be read or is too large for --all, 2 bad command line.\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-dopt: %s\n%s", why.c_str(), kUsage);
  return 2;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "explorb-dopt: %s\n", why.c_str());
  return 1;
}

// Shortest text that reads back to the same double; JSON has no infinities: null.
std::string number(double v, bool json) {
  if (json && !std::isfinite(v)) return "null";
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

struct Anchored {
  double aOptimality{0}, eOptimality{0};
};

// A- and E-opt of the weighted Laplacian without vertex 0; both 0 when it is singular.
Anchored anchoredCriteria(int n, const std::vector<WeightedEdge>& edges) {
  const Eigen::Index m = n - 1;
  if (m <= 0) return {};
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m);
  for (const WeightedEdge& e : edges) {
    const Eigen::Index a = e.a - 1, b = e.b - 1;  // vertex 0's row and column are dropped
    if (a >= 0) L(a, a) += e.w;
    if (b >= 0) L(b, b) += e.w;
    if (a >= 0 && b >= 0) {
      L(a, b) -= e.w;
      L(b, a) -= e.w;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(L, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& lambda = solver.eigenvalues();  // ascending
  if (solver.info() != Eigen::Success || !(lambda(0) > 0)) return {};
  return {static_cast<double>(m) / lambda.cwiseInverse().sum(), lambda(0)};
}

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  bool help = false, json = false, all = false;
  cli::Parser p;
  p.stopFlag("-h,--help", help);
  p.flag("--json", json);
  p.flag("--all", all);
  const std::string error = p.parse({argv + 1, argv + argc}, [&file](const std::string& arg) -> std::string {
    if (!arg.empty() && arg[0] == '-') return "unknown argument '" + arg + "'";
    if (!file.empty()) return "one file only, got '" + file + "' and '" + arg + "'";
    file = arg;
    return "";
  });
  if (!error.empty()) return usage(error);
  if (help) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (file.empty()) return usage("no g2o file given");

  if (std::filesystem::is_directory(file)) return fail(file + ": a folder (expected a g2o file)");
  std::ifstream in(file);
  if (!in) return fail(file + ": cannot open");
  auto read = readG2o(in, file);
  if (auto* e = std::get_if<std::string>(&read)) return fail(*e);
  const PoseGraph& g = std::get<PoseGraph>(read);
  const int n = static_cast<int>(g.vertices.size());
  if (n == 0) return fail(file + ": no VERTEX_SE3:QUAT records (expected a pose graph)");
  if (all && n > kMaxDenseVertices) {
    return fail(file + ": " + std::to_string(n) + " vertices; --all computes dense eigenvalues, up to " +
                std::to_string(kMaxDenseVertices) + " vertices (without --all: log t and D-opt of any size)");
  }

  // An edge of weight 0 (an information that is not positive definite) adds nothing to L.
  std::vector<WeightedEdge> weighted;
  for (const Edge& e : g.edges) {
    if (e.weight > 0) weighted.push_back({e.from, e.to, e.weight});
  }
  const double logTrees = logSpanningTrees(n, weighted);
  const bool connected = logTrees > -std::numeric_limits<double>::infinity();
  const double dOpt = connected ? std::exp(logDOptimality(n, logTrees)) : 0.0;
  const Anchored anchored = all && connected ? anchoredCriteria(n, weighted) : Anchored{};

  std::vector<std::pair<std::string, std::string>> fields = {
      {"vertices", std::to_string(n)},
      {"edges", std::to_string(g.edges.size())},
      {"uninformative_edges", std::to_string(g.edges.size() - weighted.size())},
      {"connected", connected ? "true" : "false"},
      {"log_spanning_trees", number(logTrees, json)},
      {"d_optimality", number(dOpt, json)},
  };
  if (all) {
    fields.emplace_back("a_optimality", number(anchored.aOptimality, json));
    fields.emplace_back("e_optimality", number(anchored.eOptimality, json));
  }
  if (json) {
    std::string line = "{";
    for (const auto& [key, value] : fields) line += (line.size() > 1 ? ",\"" : "\"") + key + "\":" + value;
    std::printf("%s}\n", line.c_str());
  } else {
    for (const auto& [key, value] : fields) std::printf("%s: %s\n", key.c_str(), value.c_str());
  }
  return 0;
}
