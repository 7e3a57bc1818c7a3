#include "sim_bridge/ground/report/Metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace explorb::report {
TrajectoryErrors trajectoryErrors(const RunFolder& run) {
  TrajectoryErrors out;
  for (const char* name : {"trajectory.tum", "ground_truth.tum"}) {
    if (const InputFile& f = run.file(name); f.status != FileStatus::Ok) {
      out.ateError = std::string(name) + " is " + toString(f.status);
      return out;
    }
  }
  for (const auto& [name, poses] :
       {std::pair{"trajectory.tum", &run.estimate}, std::pair{"ground_truth.tum", &run.groundTruth}}) {
    if (poses->empty()) {
      out.ateError = std::string(name) + " holds no poses";
      return out;
    }
  }
  auto ate = formats::absoluteTrajectoryError(run.groundTruth, run.estimate, kMaxStampDifference);
  if (auto* e = std::get_if<std::string>(&ate)) {
    out.ateError = "trajectory.tum against ground_truth.tum: " + *e;
    return out;
  }
  out.ate = std::get<formats::AteResult>(ate);
  out.unalignedRmse = out.ate->unalignedRmse;
  return out;
}

nlohmann::ordered_json metricsJson(const RunFolder& run, const TrajectoryErrors& errors, const ReportContext& context) {
  using Json = nlohmann::ordered_json;
  Json m = {{"run_dir", run.dir}, {"world", context.world}, {"map_background", context.background}};

  Json files = Json::object(), problems = Json::object();
  for (const InputFile& f : run.files) {
    files[f.name] = toString(f.status);
    if (!f.error.empty()) problems[f.name] = f.error;
  }
  m["files"] = std::move(files);
  m["file_errors"] = std::move(problems);

  if (errors.ate) {
    m["ate"] = {{"rmse_m", errors.ate->rmse},
                {"mean_m", errors.ate->mean},
                {"median_m", errors.ate->median},
                {"max_m", errors.ate->max},
                {"pairs", errors.ate->pairs},
                {"aligned", "se3"},
                {"max_stamp_difference_s", kMaxStampDifference}};
  } else {
    m["ate"] = nullptr;
    m["ate_error"] = errors.ateError;
  }
  m["ate_unaligned_rmse_m"] = errors.unalignedRmse ? Json(*errors.unalignedRmse) : Json();
  m["poses"] = {{"estimate", run.estimate.size()}, {"ground_truth", run.groundTruth.size()}};

  if (run.poseGraph) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    std::size_t uninformative = 0;
    for (const formats::Edge& e : run.poseGraph->edges) {
      if (e.weight > 0) {
        lo = std::min(lo, e.weight);
        hi = std::max(hi, e.weight);
      } else {
        ++uninformative;
      }
    }
    m["pose_graph"] = {{"vertices", run.poseGraph->vertices.size()},
                       {"edges", run.poseGraph->edges.size()},
                       {"uninformative_edges", uninformative},
                       {"min_weight", hi > 0 ? Json(lo) : Json()},
                       {"max_weight", hi > 0 ? Json(hi) : Json()}};
  } else {
    m["pose_graph"] = nullptr;
  }

  m["robot"] = json::toJson(run.robot);
  m["sim"] = json::toJson(run.sim);
  const json::Value* collisions = run.sim.isObject() ? run.sim.find("collisions") : nullptr;
  m["collisions"] = collisions != nullptr ? json::toJson(*collisions) : Json();

  if (run.timing) {
    Json misses = Json::object(), table = Json::array();
    for (const TaskTiming& t : *run.timing) {
      misses[t.name] = t.budgetMisses;
      table.push_back(json::toJson(t.row));
    }
    m["budget_misses"] = std::move(misses);
    m["timing"] = std::move(table);
  } else {
    m["budget_misses"] = nullptr;
    m["timing"] = nullptr;
  }
  return m;
}

}  // namespace explorb::report
