#include "firmware_app/slam/geometry/RigidAlignment.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

namespace explorb::slam {
namespace {

constexpr double kRankRatio = 1e-10;      // second / first singular value of C below this: rank < 2
constexpr double kMinSampleSine2 = 1e-2;  // a sample's triangle: sine of its angle >= 0.1
constexpr double kMinTolerance = 1e-12;   // m^2: the refit's weights are 1 / max(m_i, this)

// Umeyama on the correspondences idx[0..count) (all of a when idx is null), weight(i) each.
template <typename Weight>
RigidFit umeyama(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const std::size_t* idx, std::size_t count,
                 Weight weight) {
  RigidFit fit;
  Vec3 muA = Vec3::Zero(), muB = Vec3::Zero();
  double sum = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = idx != nullptr ? idx[k] : k;
    const double w = weight(i);
    if (!(w > 0)) continue;
    muA += w * a[i];
    muB += w * b[i];
    sum += w;
    ++fit.points;
  }
  if (fit.points == 0) return fit;
  muA /= sum;
  muB /= sum;
  Mat3 C = Mat3::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = idx != nullptr ? idx[k] : k;
    const double w = weight(i);
    if (w > 0) C.noalias() += w * (b[i] - muB) * (a[i] - muA).transpose();
  }
  const Eigen::JacobiSVD<Mat3> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 S = Mat3::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) S(2, 2) = -1;
  fit.T.linear() = svd.matrixU() * S * svd.matrixV().transpose();
  fit.T.translation() = muB - fit.T.linear() * muA;
  const Vec3 sigma = svd.singularValues();  // decreasing
  fit.unique = fit.points >= 3 && sigma(0) > 0 && sigma(1) > kRankRatio * sigma(0);
  return fit;
}

// A triangle far enough from a line: |e1 x e2|^2 > sine^2 |e1|^2 |e2|^2 (false for coincident points).
bool wellShaped(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  return e1.cross(e2).squaredNorm() > kMinSampleSine2 * e1.squaredNorm() * e2.squaredNorm();
}

// Whether i and j can both be inliers of a rigid motion: it keeps |a_i - a_j|, and each end may
// move by up to its tolerance.
bool distancesAgree(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const std::vector<double>& m, std::size_t i,
                    std::size_t j) {
  return std::fabs((a[i] - a[j]).norm() - (b[i] - b[j]).norm()) <= std::sqrt(m[i]) + std::sqrt(m[j]);
}

int countInliers(const SE3& T, const std::vector<Vec3>& a, const std::vector<Vec3>& b, const std::vector<double>& m,
                 std::vector<char>& inlier) {
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    inlier[i] = (T * a[i] - b[i]).squaredNorm() <= m[i];
    n += inlier[i];
  }
  return n;
}

}  // namespace

RigidFit fitRigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const std::vector<double>* weights) {
  if (a.size() != b.size() || (weights != nullptr && weights->size() != a.size())) return {};
  if (weights == nullptr) return umeyama(a, b, nullptr, a.size(), [](std::size_t) { return 1.0; });
  return umeyama(a, b, nullptr, a.size(), [weights](std::size_t i) { return (*weights)[i]; });
}

std::optional<SE3> alignRigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                              const std::vector<double>* weights) {
  const RigidFit fit = fitRigid(a, b, weights);
  if (!fit.unique) return std::nullopt;
  return fit.T;
}

RigidRansacResult ransacRigid(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                              const std::vector<double>& maxSquaredError, const RigidRansacOptions& o) {
  RigidRansacResult r;
  const std::size_t n = a.size();
  r.inlier.assign(n, 0);
  if (b.size() != n || maxSquaredError.size() != n || n < 3) return r;
  const auto& m = maxSquaredError;
  std::mt19937 rng(o.seed);
  auto draw = [&] { return static_cast<std::size_t>(rng() % n); };
  std::vector<char> current(n, 0);
  int bestCount = 0, limit = o.maxIterations;
  SE3 best = SE3::Identity();
  while (r.iterations < limit) {
    ++r.iterations;
    std::size_t s[3];
    s[0] = draw();
    do s[1] = draw();
    while (s[1] == s[0]);
    do s[2] = draw();
    while (s[2] == s[0] || s[2] == s[1]);
    if (!distancesAgree(a, b, m, s[0], s[1]) || !distancesAgree(a, b, m, s[0], s[2]) ||
        !distancesAgree(a, b, m, s[1], s[2]))
      continue;
    if (!wellShaped(a[s[0]], a[s[1]], a[s[2]]) || !wellShaped(b[s[0]], b[s[1]], b[s[2]])) continue;
    const RigidFit fit = umeyama(a, b, s, 3, [](std::size_t) { return 1.0; });
    if (!fit.unique) continue;
    const int count = countInliers(fit.T, a, b, m, current);
    if (count <= bestCount) continue;
    bestCount = count;
    best = fit.T;
    std::swap(r.inlier, current);
    // Samples for `probability` of one all-inlier sample at the inlier ratio w seen so far.
    const double w = static_cast<double>(count) / static_cast<double>(n);
    const double needed = w >= 1 ? 0.0 : std::ceil(std::log(1 - o.probability) / std::log(1 - w * w * w));
    if (needed < limit) limit = static_cast<int>(std::max(needed, 0.0));
  }
  if (bestCount == 0) return r;
  // Refit on the inliers, inverse-tolerance weights; kept unless it explains fewer points.
  std::vector<std::size_t> idx;
  idx.reserve(static_cast<std::size_t>(bestCount));
  for (std::size_t i = 0; i < n; ++i)
    if (r.inlier[i]) idx.push_back(i);
  const RigidFit refit =
      umeyama(a, b, idx.data(), idx.size(), [&m](std::size_t i) { return 1 / std::max(m[i], kMinTolerance); });
  if (refit.unique) {
    const int count = countInliers(refit.T, a, b, m, current);
    if (count >= bestCount) {
      bestCount = count;
      best = refit.T;
      std::swap(r.inlier, current);
    }
  }
  r.T = best;
  r.inliers = bestCount;
  Vec3 mean = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += r.inlier[i] != 0 ? b[i] : Vec3::Zero();
  mean /= static_cast<double>(bestCount);
  Mat3 cov = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (r.inlier[i] != 0) cov += (b[i] - mean) * (b[i] - mean).transpose();
  }
  cov /= static_cast<double>(bestCount);
  r.thickness =
      std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Mat3>(cov, Eigen::EigenvaluesOnly).eigenvalues()(0)));
  r.found = bestCount >= o.minInliers && r.thickness >= o.minThickness;
  return r;
}

}  // namespace explorb::slam
