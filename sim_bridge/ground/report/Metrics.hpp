#pragma once
// metrics.json: the trajectory error of a run and what the robot and the simulator said about it.
// The ATE is formats::absoluteTrajectoryError (TUM association within kMaxStampDifference,
// SE(3) alignment); the unaligned RMSE takes the same pairs without moving the estimate, which is
// meaningful because the robot's map frame is the world frame (it starts at the world origin).
#include <optional>
#include <string>

#include "drivers/formats/Ate.hpp"
#include "sim_bridge/ground/report/Json.hpp"
#include "sim_bridge/ground/report/RunFolder.hpp"

namespace explorb::report {

constexpr double kMaxStampDifference = 0.02;  // s, estimate to ground truth

struct TrajectoryErrors {
  std::optional<formats::AteResult> ate;  // empty when a trajectory is not ok or fewer than 3 poses associate
  std::string ateError;                   // why it is empty
  std::optional<double> unalignedRmse;    // m, over the same pairs; empty with the ATE
};

[[nodiscard]] TrajectoryErrors trajectoryErrors(const RunFolder& run);

struct ReportContext {
  std::string world;       // the World's name ("small_house", "procedural-1", ...)
  std::string background;  // what map.png's background is drawn from
};

// The document written as metrics.json (keys in a fixed order; absent things are null).
[[nodiscard]] nlohmann::ordered_json metricsJson(const RunFolder& run, const TrajectoryErrors& errors,
                                                 const ReportContext& context);

}  // namespace explorb::report
