// explorb-slam-offline: the SLAM's offline companion. This stage: the TUM benchmark's absolute
// trajectory error of a trajectory against a reference (running the SLAM itself on a TUM folder,
// --tum DIR, comes with the tracking front end of issue 6).
//   explorb-slam-offline --ate GROUNDTRUTH --traj ESTIMATE [--max-difference S] [--json]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware_app/slam/eval/Ate.hpp"

namespace {

const char* kUsage =
    "usage: explorb-slam-offline --ate GROUNDTRUTH --traj ESTIMATE [--max-difference S] [--json]\n"
    "  Absolute trajectory error (TUM benchmark): poses associated by timestamp (closest first,\n"
    "  |dt| <= S, default 0.02 s), the estimate aligned rigidly (no scale), position errors in m.\n"
    "  Both files: \"timestamp tx ty tz qx qy qz qw\" per line, '#' comments.\n"
    "Exit codes: 0 ok, 1 a file could not be read or too few poses associate, 2 bad command line.\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-slam-offline: %s\n%s", why.c_str(), kUsage);
  return 2;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "explorb-slam-offline: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace explorb::slam;
  const std::vector<std::string> a(argv + 1, argv + argc);
  if (!a.empty() && (a[0] == "--help" || a[0] == "-h")) {
    std::printf("%s", kUsage);
    return 0;
  }
  std::string reference, estimate;
  double maxDifference = 0.02;
  bool json = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool hasValue = i + 1 < a.size();
    if (a[i] == "--ate" && hasValue) reference = a[++i];
    else if (a[i] == "--traj" && hasValue) estimate = a[++i];
    else if (a[i] == "--max-difference" && hasValue) {
      char* end = nullptr;
      maxDifference = std::strtod(a[++i].c_str(), &end);
      if (*end != '\0' || !(maxDifference > 0 && maxDifference < 10)) return usage("--max-difference expects seconds in (0, 10)");
    } else if (a[i] == "--json") json = true;
    else if (a[i] == "--tum") return usage("--tum DIR (running the SLAM on a TUM folder) is not in this build yet (issue 6)");
    else return usage("bad or incomplete argument '" + a[i] + "'");
  }
  if (reference.empty() || estimate.empty()) return usage("--ate GROUNDTRUTH and --traj ESTIMATE are required");
  auto ref = tum::readTrajectory(reference);
  if (auto* e = std::get_if<std::string>(&ref)) return fail(*e);
  auto est = tum::readTrajectory(estimate);
  if (auto* e = std::get_if<std::string>(&est)) return fail(*e);
  auto ate = eval::absoluteTrajectoryError(std::get<0>(ref), std::get<0>(est), maxDifference);
  if (auto* e = std::get_if<std::string>(&ate)) return fail(*e);
  const eval::AteResult& r = std::get<eval::AteResult>(ate);
  if (json) {
    std::printf("{\"pairs\": %zu, \"rmse_m\": %.6f, \"mean_m\": %.6f, \"median_m\": %.6f, \"max_m\": %.6f}\n", r.pairs, r.rmse, r.mean,
                r.median, r.max);
  } else {
    std::printf("ATE over %zu pose pairs: RMSE %.4f m, mean %.4f m, median %.4f m, max %.4f m\n", r.pairs, r.rmse, r.mean,
                r.median, r.max);
  }
  return 0;
}
