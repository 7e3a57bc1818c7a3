#pragma once
// The TUM benchmark's absolute trajectory error: estimated and reference poses associated by
// timestamp (closest pairs first, each pose used once, |dt| <= maxDifference), the estimate
// aligned to the reference by the rigid motion that minimises the squared position errors
// (Horn / Umeyama without scale), then statistics of the remaining position errors.
#include <string>
#include <variant>
#include <vector>

#include "drivers/formats/Tum.hpp"

namespace explorb::formats {

struct AteResult {
  std::size_t pairs{0};
  double rmse{0}, mean{0}, median{0}, max{0};  // m
  double unalignedRmse{0};                     // m, the same pairs before the alignment (for frames known to coincide)
  Eigen::Isometry3d alignment{Eigen::Isometry3d::Identity()};  // reference = alignment * estimate
};

// Fails (with the reason) when fewer than 3 pairs associate.
std::variant<AteResult, std::string> absoluteTrajectoryError(const std::vector<tum::StampedPose>& reference,
                                                             const std::vector<tum::StampedPose>& estimate,
                                                             double maxDifference = 0.02);

}  // namespace explorb::formats
