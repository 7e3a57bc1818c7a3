#include "drivers/formats/Ate.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace explorb::formats {

std::variant<AteResult, std::string> absoluteTrajectoryError(const std::vector<tum::StampedPose>& unsortedReference,
                                                             const std::vector<tum::StampedPose>& estimate,
                                                             double maxDifference) {
  std::vector<tum::StampedPose> reference = unsortedReference;
  std::sort(reference.begin(), reference.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  // Association: every candidate pair within the window, closest first (associate.py's rule).
  struct Candidate {
    double dt;
    std::size_t ref, est;
  };
  std::vector<Candidate> candidates;
  for (std::size_t e = 0; e < estimate.size(); ++e) {
    const auto lo = std::lower_bound(reference.begin(), reference.end(), estimate[e].stamp - maxDifference,
                                     [](const tum::StampedPose& p, double t) { return p.stamp < t; });
    for (auto it = lo; it != reference.end() && it->stamp <= estimate[e].stamp + maxDifference; ++it) {
      candidates.push_back(
          {std::fabs(it->stamp - estimate[e].stamp), static_cast<std::size_t>(it - reference.begin()), e});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.dt < b.dt; });
  std::vector<bool> refUsed(reference.size()), estUsed(estimate.size());
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;  // (reference, estimate) positions
  for (const Candidate& c : candidates) {
    if (refUsed[c.ref] || estUsed[c.est]) continue;
    refUsed[c.ref] = estUsed[c.est] = true;
    pairs.emplace_back(reference[c.ref].pose.translation(), estimate[c.est].pose.translation());
  }
  if (pairs.size() < 3) {
    return "only " + std::to_string(pairs.size()) + " poses associate within " + std::to_string(maxDifference) +
           " s (expected at least 3: are both trajectories on the same clock?)";
  }
  // Horn / Umeyama without scale (Eigen's umeyama, the det fix included): estimate -> reference.
  // Collinear positions (a straight run) have no unique alignment, but any of the minimisers gives
  // the error.
  Eigen::Matrix3Xd ref(3, static_cast<Eigen::Index>(pairs.size())), est(3, static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    ref.col(static_cast<Eigen::Index>(i)) = pairs[i].first;
    est.col(static_cast<Eigen::Index>(i)) = pairs[i].second;
  }
  AteResult out;
  out.alignment.matrix() = Eigen::umeyama(est, ref, false);
  std::vector<double> errors;
  errors.reserve(pairs.size());
  double sum = 0, sum2 = 0, unaligned2 = 0;
  for (const auto& [r, e] : pairs) {
    unaligned2 += (r - e).squaredNorm();
    const double err = (r - out.alignment * e).norm();
    errors.push_back(err);
    sum += err;
    sum2 += err * err;
  }
  std::sort(errors.begin(), errors.end());
  out.pairs = pairs.size();
  out.rmse = std::sqrt(sum2 / static_cast<double>(errors.size()));
  out.unalignedRmse = std::sqrt(unaligned2 / static_cast<double>(errors.size()));
  out.mean = sum / static_cast<double>(errors.size());
  out.median = errors[errors.size() / 2];
  out.max = errors.back();
  return out;
}

}  // namespace explorb::formats
