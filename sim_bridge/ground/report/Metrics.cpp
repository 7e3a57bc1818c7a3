#include "sim_bridge/ground/report/Metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace explorb::report {
namespace {

json::Value count(std::size_t n) { return json::Value::number(static_cast<double>(n)); }

}  // namespace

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

json::Value metricsJson(const RunFolder& run, const TrajectoryErrors& errors, const ReportContext& context) {
  using json::Value;
  Value m = Value::object();
  m.set("run_dir", Value::string(run.dir));
  m.set("world", Value::string(context.world));
  m.set("map_background", Value::string(context.background));

  Value files = Value::object(), problems = Value::object();
  for (const InputFile& f : run.files) {
    files.set(f.name, Value::string(toString(f.status)));
    if (!f.error.empty()) problems.set(f.name, Value::string(f.error));
  }
  m.set("files", std::move(files));
  m.set("file_errors", std::move(problems));

  if (errors.ate) {
    Value ate = Value::object();
    ate.set("rmse_m", Value::number(errors.ate->rmse));
    ate.set("mean_m", Value::number(errors.ate->mean));
    ate.set("median_m", Value::number(errors.ate->median));
    ate.set("max_m", Value::number(errors.ate->max));
    ate.set("pairs", count(errors.ate->pairs));
    ate.set("aligned", Value::string("se3"));
    ate.set("max_stamp_difference_s", Value::number(kMaxStampDifference));
    m.set("ate", std::move(ate));
  } else {
    m.set("ate", Value());
    m.set("ate_error", Value::string(errors.ateError));
  }
  m.set("ate_unaligned_rmse_m", errors.unalignedRmse ? Value::number(*errors.unalignedRmse) : Value());

  Value poses = Value::object();
  poses.set("estimate", count(run.estimate.size()));
  poses.set("ground_truth", count(run.groundTruth.size()));
  m.set("poses", std::move(poses));

  if (run.poseGraph) {
    Value g = Value::object();
    g.set("vertices", count(run.poseGraph->vertices.size()));
    g.set("edges", count(run.poseGraph->edges.size()));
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
    g.set("uninformative_edges", count(uninformative));
    g.set("min_weight", hi > 0 ? Value::number(lo) : Value());
    g.set("max_weight", hi > 0 ? Value::number(hi) : Value());
    m.set("pose_graph", std::move(g));
  } else {
    m.set("pose_graph", Value());
  }

  m.set("robot", run.robot);
  m.set("sim", run.sim);
  const Value* collisions = run.sim.isObject() ? run.sim.find("collisions") : nullptr;
  m.set("collisions", collisions != nullptr ? *collisions : Value());

  if (run.timing) {
    Value misses = Value::object(), table = Value::array();
    for (const TaskTiming& t : *run.timing) {
      misses.set(t.name, Value::number(static_cast<double>(t.budgetMisses)));
      table.push(t.row);
    }
    m.set("budget_misses", std::move(misses));
    m.set("timing", std::move(table));
  } else {
    m.set("budget_misses", Value());
    m.set("timing", Value());
  }
  return m;
}

}  // namespace explorb::report
