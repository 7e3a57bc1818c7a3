// explorb-bench-dopt: the D-optimality budgets (issue 8) on pose graphs of 100, 1,000 and 10,000
// vertices (a chain with loop closures, like a trajectory that revisits places), on one core
// (a timed tool, like explorb-bench-slam):
//   1. one D-opt evaluation, logSpanningTrees (sparse CHOLMOD log-det of the reduced Laplacian),
//      side by side with the reference approach: the dense log-determinant of the anchored
//      Laplacian (the reference Python code's numpy slogdet), with Eigen's LLT and PartialPivLU
//      (goal: dense / sparse >= 100 at 1,000 vertices); all three must agree (relative 1e-8);
//   2. candidate branches: BaseGraph::factorize once per decision, then logTreesWith per candidate
//      (k = 8 new vertices, 0-3 loop closures into old vertices; goal: <= 1 ms at 10,000), with a
//      full logSpanningTrees of base + branch (and a dense LLT up to 1,000) as the peer; incremental
//      and full must agree (relative 1e-9);
//   3. graph_extraction (ExtractionBench.hpp): the pose graph from a synthetic map of --keyframes
//      keyframes (100 points made at each), full rebuild next to the incremental extractor.
//   explorb-bench-dopt [--max-vertices N] [--candidates N] [--no-dense-10000] [--keyframes N] [--only-extraction]
// Goals missed still exit 0; a disagreement (or a failed factorisation) exits 1; bad arguments exit 2.
#include <sched.h>
#include <sys/resource.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "firmware_app/decision/DOptimality.hpp"
#include "tests/benchmark/dopt/ExtractionBench.hpp"
#include "tests/support/PinCpu.hpp"
#include "tests/support/Percentiles.hpp"

namespace explorb::bench {
namespace {

using decision::WeightedEdge;
using Clock = std::chrono::steady_clock;

constexpr int kBranch = 8;             // new vertices per candidate
constexpr double kRowSeconds = 0.5;    // each timed row: repeated for this long...
constexpr int kMinRuns = 5;            // ...and at least this often
constexpr double kSliceMs = 20;        // sparse runs per round between two dense ones
constexpr int kDenseOnceFrom = 10000;  // dense rows from this size: one run
constexpr int kDenseCandidates = 10;   // candidates scored densely too (n <= 1000)
constexpr double kSpeedupGoal = 100, kCandidateGoalMs = 1;
constexpr double kDenseTol = 1e-8, kIncrementalTol = 1e-9;

const char* kUsage =
    "usage: explorb-bench-dopt [--max-vertices N] [--candidates N] [--no-dense-10000] [--keyframes N] "
    "[--only-extraction]\n"
    "  --max-vertices: the sizes 100, 1000, 10000 up to N (default 10000); --candidates: branches per\n"
    "  size (default 100); --no-dense-10000: skip the dense baseline at 10,000 (minutes on one core);\n"
    "  --keyframes: the extraction map's keyframes, 100 points made at each (default 600);\n"
    "  --only-extraction: the graph_extraction section only.\n"
    "Exit codes: 0 measured (goals missed or not), 1 a result disagreed or failed, 2 bad command line.\n";

const char* verdict(bool ok) { return ok ? "ok" : "MISSED"; }
double relDiff(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

using Stats = test::Percentiles;
Stats stats(std::vector<double> v) { return test::percentiles(std::move(v), std::numeric_limits<double>::quiet_NaN()); }

// Runs f (which returns its own time in ms) until kRowSeconds have passed and kMinRuns are done, or
// maxRuns are done.
template <class F>
Stats repeat(F&& f, int maxRuns = 1'000'000) {
  std::vector<double> t;
  double total = 0;
  while (static_cast<int>(t.size()) < maxRuns && (total < kRowSeconds * 1e3 || static_cast<int>(t.size()) < kMinRuns)) {
    t.push_back(f());
    total += t.back();
  }
  return stats(t);
}

// Involuntary context switches of this thread so far (preemptions).
long involuntarySwitches() {
  rusage u{};
  return getrusage(RUSAGE_THREAD, &u) == 0 ? u.ru_nivcsw : -1;
}

double odometryWeight(int v) { return 1.0 + v % 7; }

// A chain 0..n-1 (odometry) plus about n/20 loop closures between vertices at least 20 apart.
std::vector<WeightedEdge> poseGraph(int n, std::mt19937& rng) {
  std::vector<WeightedEdge> edges;
  for (int v = 1; v < n; ++v) edges.push_back({v - 1, v, odometryWeight(v)});
  std::uniform_int_distribution<int> vertex(0, n - 1);
  std::uniform_real_distribution<double> w(0.2, 2.0);
  for (int loops = 0; loops < n / 20;) {
    const int a = vertex(rng), b = vertex(rng);
    if (std::abs(a - b) < 20) continue;
    edges.push_back({std::max(a, b), std::min(a, b), w(rng)});  // from the later pose back to the earlier
    ++loops;
  }
  return edges;
}

// k new vertices n..n+k-1 hanging off the last vertex, odometry along them, 0-3 loop closures from
// branch vertices into random old vertices.
std::vector<WeightedEdge> branch(int n, std::mt19937& rng) {
  std::vector<WeightedEdge> b{{n - 1, n, odometryWeight(n)}};
  for (int i = 1; i < kBranch; ++i) b.push_back({n + i - 1, n + i, odometryWeight(n + i)});
  std::uniform_int_distribution<int> loops(0, 3), fresh(n, n + kBranch - 1), old(0, n - 1);
  std::uniform_real_distribution<double> w(0.2, 2.0);
  for (int l = loops(rng); l > 0; --l) b.push_back({fresh(rng), old(rng), w(rng)});
  return b;
}

// The dense anchored Laplacian (vertex 0's row and column removed), into A (its storage reused).
void anchoredLaplacian(int n, std::span<const WeightedEdge> edges, Eigen::MatrixXd& A) {
  A.setZero(n - 1, n - 1);
  for (const WeightedEdge& e : edges) {
    const int i = e.a - 1, j = e.b - 1;
    if (i >= 0) A(i, i) += e.w;
    if (j >= 0) A(j, j) += e.w;
    if (i >= 0 && j >= 0) {
      A(i, j) -= e.w;
      A(j, i) -= e.w;
    }
  }
}

enum class Dense { Llt, Lu };

// The reference: build A (buildMs), factorise it in place and take the log-det (return: factor + log-det ms).
// LLT: 2 sum log L_ii; LU: log |det| from U's diagonal, like slogdet (NaN if its sign is not +1).
double denseLogDet(Dense kind, int n, std::span<const WeightedEdge> edges, Eigen::MatrixXd& A, double& logDet,
                   double& buildMs) {
  const auto t0 = Clock::now();
  anchoredLaplacian(n, edges, A);
  const auto t1 = Clock::now();
  if (kind == Dense::Llt) {
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(A);
    logDet = llt.info() == Eigen::Success ? 2 * llt.matrixLLT().diagonal().array().log().sum()
                                          : std::numeric_limits<double>::quiet_NaN();
  } else {
    const Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>> lu(A);
    double sign = static_cast<double>(lu.permutationP().determinant()), sum = 0;
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      const double u = lu.matrixLU()(i, i);
      sign *= u < 0 ? -1.0 : 1.0;
      sum += std::log(std::fabs(u));
    }
    logDet = sign > 0 ? sum : std::numeric_limits<double>::quiet_NaN();
  }
  const auto t2 = Clock::now();
  buildMs = ms(t0, t1);
  return ms(t1, t2);
}

enum class Fmt { Fixed3, Fixed4, Ratio, Sci };

// v as text ("-" when NaN: not measured).
std::string num(double v, Fmt f = Fmt::Fixed3) {
  if (std::isnan(v)) return "-";
  char b[32];
  if (f == Fmt::Ratio)
    std::snprintf(b, sizeof b, "%.0fx", v);
  else if (f == Fmt::Sci)
    std::snprintf(b, sizeof b, "%.1e", v);
  else
    std::snprintf(b, sizeof b, "%.*f", f == Fmt::Fixed3 ? 3 : 4, v);
  return b;
}

// 1.: one evaluation per size, sparse and dense. False on a disagreement.
bool evaluationRows(const std::vector<int>& sizes, bool dense10000) {
  std::printf(
      "\n== one D-opt evaluation: log t(G) of the anchored Laplacian, ms (median of the runs, their count in "
      "brackets)\n");
  std::printf("  %6s %6s %13s | %9s %15s %15s | %9s %9s | %9s %9s | %-16s %s\n", "n", "edges", "log t(G)", "sparse",
              "dense LLT", "dense LU", "LLT/sp", "LU/sp", "rd LLT", "rd LU", "goal", "");
  bool agree = true;
  for (const int n : sizes) {
    std::mt19937 rng(8);
    const std::vector<WeightedEdge> edges = poseGraph(n, rng);
    // Interleaved rounds, so that a changing background load weighs on both sides alike: a slice of
    // sparse runs (kSliceMs, at least kMinRuns), then one dense LLT and one dense LU (in the first
    // round only from kDenseOnceFrom vertices); at least kMinRuns rounds and 3 kRowSeconds in all.
    const bool withDense = n < kDenseOnceFrom || dense10000;
    double logT = 0, logLlt = std::numeric_limits<double>::quiet_NaN(), logLu = logLlt;
    std::vector<double> sp, llt, lu, build;
    Eigen::MatrixXd A;  // 800 MB at 10,000: one matrix, reused
    const auto start = Clock::now();
    for (int round = 0; round < kMinRuns || ms(start, Clock::now()) < 3 * kRowSeconds * 1e3; ++round) {
      for (double slice = 0; static_cast<int>(sp.size()) < kMinRuns * (round + 1) || slice < kSliceMs;) {
        const auto t0 = Clock::now();
        logT = decision::logSpanningTrees(n, edges);
        sp.push_back(ms(t0, Clock::now()));
        slice += sp.back();
      }
      if (withDense && (round == 0 || n < kDenseOnceFrom)) {
        build.push_back(0);
        llt.push_back(denseLogDet(Dense::Llt, n, edges, A, logLlt, build.back()));
        lu.push_back(denseLogDet(Dense::Lu, n, edges, A, logLu, build.back()));
      }
    }
    const Stats sparse = stats(sp), lltS = stats(llt), luS = stats(lu);
    const double buildMs = stats(build).p50;
    const double rdLlt = relDiff(logLlt, logT), rdLu = relDiff(logLu, logT);
    const bool ok = std::isfinite(logT) && (!withDense || (rdLlt <= kDenseTol && rdLu <= kDenseTol));
    agree = agree && ok;
    const double speedup = lltS.p50 / sparse.p50;
    const bool goalRow = n == 1000;
    std::printf("  %6d %6zu %13.6f | %9s %9s (%3zu) %9s (%3zu) | %9s %9s | %9s %9s | %-16s %s\n", n, edges.size(), logT,
                num(sparse.p50).c_str(), num(lltS.p50).c_str(), lltS.runs, num(luS.p50).c_str(), luS.runs,
                num(speedup, Fmt::Ratio).c_str(), num(luS.p50 / sparse.p50, Fmt::Ratio).c_str(),
                num(rdLlt, Fmt::Sci).c_str(), num(rdLu, Fmt::Sci).c_str(), goalRow ? "LLT/sp >= 100x" : "",
                goalRow ? verdict(speedup >= kSpeedupGoal) : "");
    std::printf(
        "  %6s %6s %13s   sparse runs %zu, p99 %s; dense matrix build (not in the dense columns) %s ms; log D-opt "
        "%.6f%s\n",
        "", "", "", sparse.runs, num(sparse.p99).c_str(), num(buildMs).c_str(), decision::logDOptimality(n, logT),
        ok ? "" : "   DISAGREE (tolerance 1e-8) or failed");
    if (n >= kDenseOnceFrom && !dense10000)
      std::printf("  %6s   dense skipped (--no-dense-10000)\n", "");
    else if (n >= kDenseOnceFrom)
      std::printf("  %6s   dense at %d: one run each (~%.0e flops for LLT, twice that for LU)\n", "", n,
                  std::pow(n, 3) / 3);
  }
  std::printf(
      "    sparse = logSpanningTrees(n, edges): Laplacian assembly + CHOLMOD analysis + factorisation, all timed.\n");
  std::printf(
      "    dense = factorisation + log-det of the (n-1)x(n-1) anchored Laplacian, in place, without the matrix "
      "build;\n");
  std::printf(
      "    rd = |dense - sparse| / |sparse| (must be <= 1e-8); LU's log |det| as slogdet, its sign checked +1.\n");
  std::printf(
      "    The two interleaved (rounds of a 20 ms slice of sparse runs, then one LLT and one LU), so a changing\n");
  std::printf("    background load weighs on both alike.\n");
  return agree;
}

// 2.: candidate branches per size. False on a disagreement.
bool candidateRows(const std::vector<int>& sizes, int count) {
  std::printf(
      "\n== candidate branches (k = %d new vertices on the last one, 0-3 loop closures each, %d per size), ms\n",
      kBranch, count);
  std::printf("  %6s %9s | %9s %9s %9s (%3s) | %9s %9s | %9s | %9s | %-10s %s\n", "n", "factorize", "incr p50", "p99",
              "max", "rds", "full sp", "dense", "full/incr", "max rd", "goal", "");
  bool agree = true;
  for (const int n : sizes) {
    std::mt19937 rng(8);
    const std::vector<WeightedEdge> base = poseGraph(n, rng);
    std::vector<std::vector<WeightedEdge>> cands;
    for (int c = 0; c < count; ++c) cands.push_back(branch(n, rng));
    decision::BaseGraph g;
    bool factorized = true;
    const Stats factorize = repeat([&] {  // a fresh one each run: CHOLMOD's symbolic analysis included
      const auto t0 = Clock::now();
      decision::BaseGraph fresh;
      factorized = fresh.factorize(n, base) && factorized;
      const auto t1 = Clock::now();
      g = std::move(fresh);
      return ms(t0, t1);
    });
    // Incremental: whole rounds over the candidates until the row has taken kRowSeconds; a candidate's
    // time is the median of its rounds. Calls during which the thread was preempted (an involuntary
    // context switch, counted by the kernel) are counted apart.
    std::vector<double> incr(cands.size()), perCall, calm;
    std::vector<std::vector<double>> rounds(cands.size());
    double total = 0;
    for (int round = 0; round < kMinRuns || total < kRowSeconds * 1e3; ++round) {
      for (std::size_t c = 0; c < cands.size(); ++c) {
        const long switches = involuntarySwitches();
        const auto t0 = Clock::now();
        incr[c] = g.logTreesWith(kBranch, cands[c]);
        const double t = ms(t0, Clock::now());
        perCall.push_back(t);
        if (involuntarySwitches() == switches) calm.push_back(t);
        rounds[c].push_back(t);
        total += t;
      }
    }
    std::vector<double> perCandidate;
    for (const std::vector<double>& r : rounds) perCandidate.push_back(stats(r).p50);
    // The peers: a full sparse evaluation of every candidate, a dense LLT of the first few (n <= 1000).
    std::vector<double> full, dense;
    double maxRd = 0, maxRdDense = 0;
    Eigen::MatrixXd A;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      std::vector<WeightedEdge> all = base;
      all.insert(all.end(), cands[c].begin(), cands[c].end());
      const auto t0 = Clock::now();
      const double f = decision::logSpanningTrees(n + kBranch, all);
      full.push_back(ms(t0, Clock::now()));
      maxRd = std::isfinite(f) && std::isfinite(incr[c]) ? std::max(maxRd, relDiff(incr[c], f))
                                                         : std::numeric_limits<double>::infinity();
      if (n <= 1000 && static_cast<int>(c) < kDenseCandidates) {
        double d = 0, buildMs = 0;
        dense.push_back(denseLogDet(Dense::Llt, n + kBranch, all, A, d, buildMs));
        maxRdDense =
            std::isfinite(d) ? std::max(maxRdDense, relDiff(incr[c], d)) : std::numeric_limits<double>::infinity();
      }
    }
    const bool ok = factorized && maxRd <= kIncrementalTol && (dense.empty() || maxRdDense <= kDenseTol);
    agree = agree && ok;
    const Stats s = stats(perCandidate), calls = stats(perCall), calmCalls = stats(calm), fs = stats(full),
                ds = stats(dense);
    const bool goalRow = n == 10000;
    std::printf("  %6d %9s | %9.4f %9.4f %9.4f (%3zu) | %9s %9s | %9s | %9.1e | %-10s %s\n", n,
                num(factorize.p50).c_str(), s.p50, s.p99, s.max, calls.runs / s.runs, num(fs.p50, Fmt::Fixed4).c_str(),
                num(ds.p50).c_str(), num(fs.p50 / s.p50, Fmt::Ratio).c_str(), maxRd, goalRow ? "p99 <= 1" : "",
                goalRow ? verdict(s.p99 <= kCandidateGoalMs) : "");
    std::printf(
        "  %6s   every call: p99 %.4f, max %.4f ms; %zu of the %zu preempted; the others: p99 %.4f, max %.4f ms\n", "",
        calls.p99, calls.max, perCall.size() - calm.size(), perCall.size(), calmCalls.p99, calmCalls.max);
    std::printf(
        "  %6s   one decision over the %d: factorize + incremental %.1f ms, full sparse %.1f ms; dense of %zu: max rd "
        "%s%s\n",
        "", count, factorize.p50 + s.p50 * count, fs.p50 * count, dense.size(),
        dense.empty() ? "-" : num(maxRdDense, Fmt::Sci).c_str(),
        ok ? "" : "   DISAGREE (incremental vs full > 1e-9) or failed");
  }
  std::printf(
      "    factorize = a new BaseGraph's factorize, CHOLMOD analysis included (median of runs): once per decision;\n");
  std::printf(
      "    incr = logTreesWith per candidate, the median of its calls in rds rounds over all candidates; "
      "p50/p99/max\n");
  std::printf(
      "    over the candidates (p99 of 100 or fewer is the largest). Every call: all calls' times, preemptions\n");
  std::printf("    included (counted by getrusage: involuntary context switches of this thread during the call);\n");
  std::printf("    full sp = logSpanningTrees of base + branch, each candidate once;\n");
  std::printf(
      "    dense = LLT factorisation + log-det of the first %d, n <= 1000 only; max rd = max |incr - full| / |full| "
      "(<= 1e-9).\n",
      kDenseCandidates);
  return agree;
}

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-bench-dopt: %s\n%s", why.c_str(), kUsage);
  return 2;
}

bool positive(const std::string& s, int& v) {
  char* end = nullptr;
  const long n = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || n < 1 || n > 1'000'000) return false;
  v = static_cast<int>(n);
  return true;
}

}  // namespace
}  // namespace explorb::bench

int main(int argc, char** argv) {
  using namespace explorb::bench;
  const std::vector<std::string> a(argv + 1, argv + argc);
  int maxVertices = 10000, candidates = 100, keyframes = 600;
  bool dense10000 = true, onlyExtraction = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool hasValue = i + 1 < a.size();
    if (a[i] == "--help" || a[i] == "-h") {
      std::printf("%s", kUsage);
      return 0;
    }
    if (a[i] == "--no-dense-10000")
      dense10000 = false;
    else if (a[i] == "--only-extraction")
      onlyExtraction = true;
    else if (a[i] == "--keyframes" && hasValue) {
      if (!positive(a[++i], keyframes) || keyframes < 30)
        return usage("--keyframes expects 30..1000000, got '" + a[i] + "'");
    } else if (a[i] == "--max-vertices" && hasValue) {
      if (!positive(a[++i], maxVertices) || maxVertices < 100)
        return usage("--max-vertices expects 100..1000000, got '" + a[i] + "'");
    } else if (a[i] == "--candidates" && hasValue) {
      if (!positive(a[++i], candidates)) return usage("--candidates expects 1..1000000, got '" + a[i] + "'");
    } else {
      return usage("bad or incomplete argument '" + a[i] + "'");
    }
  }
  std::vector<int> sizes;
  for (const int n : {100, 1000, 10000}) {
    if (n <= maxVertices) sizes.push_back(n);
  }
  const int cpu = explorb::test::pinToOneCore();
  std::printf("explorb-bench-dopt: %s; Eigen %d.%d.%d (%s)\n",
              cpu >= 0 ? ("pinned to CPU " + std::to_string(cpu)).c_str() : "NOT pinned (sched_setaffinity failed)",
              EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, Eigen::SimdInstructionSetsInUse());
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    double load = 0;
    if (std::fscanf(f, "%lf", &load) == 1) std::printf("  load average (1 min) at the start: %.2f\n", load);
    std::fclose(f);
  }
  std::printf(
      "  graphs: chain 0..n-1 (odometry weight 1 + v %% 7) + n/20 loop closures (weight U(0.2, 2), >= 20 apart), seed "
      "8\n");
  const bool ok1 = onlyExtraction || evaluationRows(sizes, dense10000);
  const bool ok2 = onlyExtraction || candidateRows(sizes, candidates);
  const bool ok3 = extractionRows(keyframes, 100);
  if (!ok1 || !ok2 || !ok3) std::printf("\nexplorb-bench-dopt: a result DISAGREED (see the rows marked DISAGREE)\n");
  return ok1 && ok2 && ok3 ? 0 : 1;
}
