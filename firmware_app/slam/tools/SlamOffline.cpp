// explorb-slam-offline: the SLAM on a TUM RGB-D folder, and the TUM benchmark's absolute
// trajectory error.
//   explorb-slam-offline --tum DIR [--out FILE] [--ate GROUNDTRUTH] [--fx F --fy F --cx C --cy C]
//   explorb-slam-offline --ate GROUNDTRUTH --traj ESTIMATE
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "firmware_app/slam/eval/Ate.hpp"
#include "firmware_app/slam/tracking/Tracker.hpp"

namespace {

using namespace explorb::slam;

const char* kUsage =
    "usage: explorb-slam-offline --tum DIR [--out FILE] [--ate GROUNDTRUTH] [--fx F --fy F --cx C --cy C] [--verbose]\n"
    "       explorb-slam-offline --ate GROUNDTRUTH --traj ESTIMATE [--max-difference S] [--json]\n"
    "  --tum: runs the SLAM on a TUM RGB-D folder (rgb.txt + depth.txt or associations.txt, depth\n"
    "  value / 5000 = m; intrinsics from camera-intrinsics.txt or the flags), writes the camera\n"
    "  trajectory (TUM format, default ./trajectory.tum) and prints a timing table; --verbose: a line\n"
    "  per frame (state, matches, inliers, keyframe, position).\n"
    "  --ate: absolute trajectory error against GROUNDTRUTH (associated by timestamp, closest first,\n"
    "  |dt| <= S, default 0.02 s; rigid alignment without scale), of --traj or of the --tum run.\n"
    "Exit codes: 0 ok, 1 a file could not be read or too few poses associate, 2 bad command line.\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-slam-offline: %s\n%s", why.c_str(), kUsage);
  return 2;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "explorb-slam-offline: %s\n", why.c_str());
  return 1;
}

struct Percentiles {
  double p50, p99, max;
};
Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {0, 0, 0};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)], v.back()};
}

// Runs the SLAM over the folder; the tracked poses (camera to world), or an error.
std::variant<std::vector<tum::StampedPose>, std::string> runSlam(const std::string& dir, std::optional<tum::Intrinsics> flags,
                                                                bool verbose) {
  auto loaded = tum::loadDataset(dir);
  if (auto* e = std::get_if<std::string>(&loaded)) return *e;
  const tum::Dataset& ds = std::get<tum::Dataset>(loaded);
  const std::optional<tum::Intrinsics> k = flags ? flags : ds.intrinsics;
  if (!k) return dir + ": no camera-intrinsics.txt; give --fx --fy --cx --cy";
  const cv::Mat first = cv::imread(ds.frames.front().rgbPath, cv::IMREAD_GRAYSCALE);
  if (first.empty()) return ds.frames.front().rgbPath + ": cannot read the image";
  RgbdCamera cam;
  cam.fx = k->fx;
  cam.fy = k->fy;
  cam.cx = k->cx;
  cam.cy = k->cy;
  cam.bf = 0.0762 * cam.fx;  // the Kinect v1's virtual baseline (TUM: bf = 40 at fx = 525)
  OrbExtractor orb(OrbOptions{}, first.cols, first.rows);
  Tracker tracker(cam, orb.scales(), orb.invSigma2());
  BundleAdjuster adjuster;
  MappingWork work;  // local mapping runs on this thread, after each keyframe (the robot has a task)
  Frame frame;
  std::vector<tum::StampedPose> poses;
  std::vector<double> extractMs, trackMs, mappingMs;
  int lost = 0, keyframes = 0, culledPoints = 0, culledKeyframes = 0;
  for (const tum::Frame& fr : ds.frames) {
    const cv::Mat gray = cv::imread(fr.rgbPath, cv::IMREAD_GRAYSCALE);
    const cv::Mat depth = cv::imread(fr.depthPath, cv::IMREAD_UNCHANGED);
    if (gray.empty() || depth.empty() || depth.type() != CV_16UC1 || depth.size() != gray.size()) {
      return fr.rgbPath + " / " + fr.depthPath + ": cannot read (expected 8-bit colour and 16-bit depth of the same size)";
    }
    const auto t0 = std::chrono::steady_clock::now();
    buildFrame(orb, gray, depth, ds.depthFactor, fr.rgbStamp, frame);
    const auto t1 = std::chrono::steady_clock::now();
    const TrackingResult r = tracker.track(frame);
    const auto t2 = std::chrono::steady_clock::now();
    extractMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    trackMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    if (r.keyframe) {
      tracker.prepareMapping(work);
      runMapping(work, cam, orb.scales(), orb.invSigma2(), adjuster, TrackerOptions{}.mapping);
      tracker.applyMapping(work);
      culledPoints += tracker.lastMapping().culledPoints;
      culledKeyframes += tracker.lastMapping().culledKeyframes;
      mappingMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t2).count());
      frame.Tcw = tracker.map().keyframe(work.keyframe).Tcw;  // the frame is the keyframe: its adjusted pose
    }
    if (verbose) {
      const Vec3 t = frame.Tcw.inverse().translation();
      std::printf("%.3f %s matches %d inliers %d kf %d  t %.3f %.3f %.3f\n", fr.rgbStamp, toString(r.state), r.matches, r.inliers,
                  r.keyframe ? 1 : 0, t.x(), t.y(), t.z());
    }
    if (r.state == TrackingState::Ok) poses.push_back({fr.rgbStamp, frame.Tcw.inverse()});
    else ++lost;
    keyframes += r.keyframe ? 1 : 0;
  }
  const Percentiles e = percentiles(extractMs), t = percentiles(trackMs), m = percentiles(mappingMs);
  int points = 0;
  for (int p = 0; p < tracker.map().points(); ++p) points += tracker.map().point(p).bad ? 0 : 1;
  std::printf("%zu frames: %zu tracked, %d not (LOST or before initialisation); %d keyframes (%d culled), %d map points (%d culled)\n",
              ds.frames.size(), poses.size(), lost, keyframes, culledKeyframes, points, culledPoints);
  std::printf("timing (ms)      p50      p99      max\n");
  std::printf("  ORB frame  %8.2f %8.2f %8.2f\n", e.p50, e.p99, e.max);
  std::printf("  tracking   %8.2f %8.2f %8.2f\n", t.p50, t.p99, t.max);
  std::printf("  mapping    %8.2f %8.2f %8.2f   (per keyframe: triangulation, local BA)\n", m.p50, m.p99, m.max);
  return poses;
}

bool number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  if (!a.empty() && (a[0] == "--help" || a[0] == "-h")) {
    std::printf("%s", kUsage);
    return 0;
  }
  std::string reference, estimate, dir, out = "trajectory.tum";
  double maxDifference = 0.02;
  bool json = false, verbose = false;
  tum::Intrinsics k;
  int intrinsicFlags = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool hasValue = i + 1 < a.size();
    double* target = a[i] == "--fx" ? &k.fx : a[i] == "--fy" ? &k.fy : a[i] == "--cx" ? &k.cx : a[i] == "--cy" ? &k.cy : nullptr;
    if (target != nullptr && hasValue) {
      if (!number(a[++i], *target)) return usage(a[i - 1] + " expects a number");
      ++intrinsicFlags;
    } else if (a[i] == "--ate" && hasValue) reference = a[++i];
    else if (a[i] == "--traj" && hasValue) estimate = a[++i];
    else if (a[i] == "--tum" && hasValue) dir = a[++i];
    else if (a[i] == "--out" && hasValue) out = a[++i];
    else if (a[i] == "--max-difference" && hasValue) {
      if (!number(a[++i], maxDifference) || !(maxDifference > 0 && maxDifference < 10)) return usage("--max-difference expects seconds in (0, 10)");
    } else if (a[i] == "--json") json = true;
    else if (a[i] == "--verbose") verbose = true;
    else return usage("bad or incomplete argument '" + a[i] + "'");
  }
  if (intrinsicFlags != 0 && intrinsicFlags != 4) return usage("give all of --fx --fy --cx --cy, or none");
  if (dir.empty() && (reference.empty() || estimate.empty())) return usage("--tum DIR, or --ate GROUNDTRUTH with --traj ESTIMATE");
  if (!dir.empty() && !estimate.empty()) return usage("--traj is for evaluating an existing trajectory, not with --tum");

  std::vector<tum::StampedPose> est;
  if (!dir.empty()) {
    auto ran = runSlam(dir, intrinsicFlags == 4 ? std::optional<tum::Intrinsics>(k) : std::nullopt, verbose);
    if (auto* e = std::get_if<std::string>(&ran)) return fail(*e);
    est = std::move(std::get<0>(ran));
    if (const std::string e = tum::writeTrajectory(out, est); !e.empty()) return fail(e);
    std::printf("trajectory: %s\n", out.c_str());
  } else {
    auto read = tum::readTrajectory(estimate);
    if (auto* e = std::get_if<std::string>(&read)) return fail(*e);
    est = std::move(std::get<0>(read));
  }
  if (reference.empty()) return 0;
  auto ref = tum::readTrajectory(reference);
  if (auto* e = std::get_if<std::string>(&ref)) return fail(*e);
  auto ate = eval::absoluteTrajectoryError(std::get<0>(ref), est, maxDifference);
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
