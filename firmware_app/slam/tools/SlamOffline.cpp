// explorb-slam-offline: the SLAM on a TUM RGB-D folder, and the TUM benchmark's absolute
// trajectory error.
//   explorb-slam-offline --tum DIR [--out FILE] [--ate GROUNDTRUTH] [--fx F --fy F --cx C --cy C]
//                        [--vocabulary FILE|none] [--loop-after N] [--blank FROM TO] [--no-depth FROM TO]
//   explorb-slam-offline --ate GROUNDTRUTH --traj ESTIMATE
// Local mapping, loop closing and the global BA run inline after each keyframe (on the robot
// they are tasks). The trajectory is written at the end, each frame relative to its reference
// keyframe as the map finally has it (ORB-SLAM2's SaveTrajectoryTUM): loop corrections show.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "drivers/formats/Ate.hpp"
#include "drivers/formats/CommandLine.hpp"
#include "firmware_app/config/ConfigLoader.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"
#include "firmware_app/slam/tracking/Tracker.hpp"
#include "firmware_app/topology/TaskTable.hpp"

namespace {

using namespace explorb::slam;
namespace tum = explorb::formats::tum;

const char* kUsage =
    "usage: explorb-slam-offline --tum DIR [--out FILE] [--ate GROUNDTRUTH] [--fx F --fy F --cx C --cy C] [--verbose]\n"
    "                            [--vocabulary FILE|none] [--loop-after N] [--blank FROM TO] [--no-depth FROM TO]\n"
    "                            [--config FILE]\n"
    "       explorb-slam-offline --ate GROUNDTRUTH --traj ESTIMATE [--max-difference S] [--json]\n"
    "  --tum: runs the SLAM on a TUM RGB-D folder (rgb.txt + depth.txt or associations.txt, depth\n"
    "  value / 5000 = m; intrinsics from camera-intrinsics.txt or the flags), writes the camera\n"
    "  trajectory (TUM format, default ./trajectory.tum) and prints a timing table; --verbose: a line\n"
    "  per frame (state, matches, inliers, keyframe, position).\n"
    "  --vocabulary: the ORB vocabulary for relocalisation and loop closing (default: the shipped\n"
    "  one); none: neither. --loop-after: no loop detection within N keyframes of the start or the\n"
    "  last loop (default 10, ORB-SLAM2's). Fault injection: --blank replaces the frames from FROM to\n"
    "  TO s by a blank wall (uniform grey, flat depth 1.5 m); --no-depth drops their depth (a depth\n"
    "  blackout: the colour stays, every depth pixel invalid).\n"
    "  --config: the robot's configuration file (explorb.yaml), for its slam.orb.* settings and\n"
    "  camera.baseline (default: the robot's defaults).\n"
    "  --ate: absolute trajectory error against GROUNDTRUTH (associated by timestamp, closest first,\n"
    "  |dt| <= S, default 0.02 s; rigid alignment without scale), of --traj or of the --tum run.\n"
    "  With --tum it also checks each closed loop against GROUNDTRUTH and compares how well the\n"
    "  estimated and the true keyframe poses explain the map's observations (chi2 per inlier).\n"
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

struct RunOptions {
  std::optional<tum::Intrinsics> intrinsics;  // else the folder's
  bool verbose{false};
  std::string vocabulary{defaultVocabularyFile()};  // "none": no place recognition
  double blankFrom{-1}, blankTo{-1};
  double noDepthFrom{-1}, noDepthTo{-1};
  int loopAfter{LoopDetectorOptions{}.keyframesAfterLoop};
  explorb::app::Options robot;                          // --config's: slam.orb and camera.baseline, as on the robot
  const std::vector<tum::StampedPose>* truth{nullptr};  // --ate's: the observation fits at the end
};

// The ground-truth pose within 0.05 s of `stamp`, the closest; null if none.
const tum::StampedPose* closest(const std::vector<tum::StampedPose>& truth, double stamp) {
  const tum::StampedPose* best = nullptr;
  for (const tum::StampedPose& p : truth) {
    if (std::fabs(p.stamp - stamp) <= 0.05 &&
        (best == nullptr || std::fabs(p.stamp - stamp) < std::fabs(best->stamp - stamp)))
      best = &p;
  }
  return best;
}

// How well the estimated keyframes and the true ones explain the map's observations (the points
// re-optimised for each): nearly equal fits mean the images cannot tell the two trajectories apart.
void compareFits(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2, BundleAdjuster& adjuster,
                 const std::vector<tum::StampedPose>& truth) {
  std::vector<SE3> estimated, trueTcw;
  const tum::StampedPose* origin = closest(truth, map.keyframe(0).stamp);
  for (int k = 0; k < map.keyframes() && origin != nullptr; ++k) {
    const tum::StampedPose* p = closest(truth, map.keyframe(k).stamp);
    if (p == nullptr) return;
    estimated.push_back(map.keyframe(k).Tcw);
    // The truth in the map's frame: keyframe 0 where the map has it.
    trueTcw.push_back((map.keyframe(0).Tcw.inverse() * origin->pose.inverse() * p->pose).inverse());
  }
  if (trueTcw.empty()) return;
  const ObservationFit e = observationFit(map, cam, invSigma2, estimated, adjuster);
  const ObservationFit g = observationFit(map, cam, invSigma2, trueTcw, adjuster);
  std::printf(
      "observation fit (chi2 per inlier, points re-optimised): estimated keyframes %.4f (%d inliers, %d outliers), "
      "true keyframes %.4f (%d inliers, %d outliers)\n",
      e.chi2PerObservation, e.inliers, e.outliers, g.chi2PerObservation, g.inliers, g.outliers);
}

// A tracked frame, kept relative to its reference keyframe until the end.
struct TrackedFrame {
  double stamp;
  int keyframe;
  SE3 Tcr;
};

struct SlamRun {
  std::vector<tum::StampedPose> poses;           // camera to world
  std::vector<std::pair<double, double>> loops;  // the stamps of each closed loop's two keyframes
};

// Loop closing and the global BA after a mapped keyframe, inline.
bool closeLoops(Tracker& tracker, const RgbdCamera& cam, const std::vector<float>& invSigma2, BundleAdjuster& adjuster,
                double stamp, std::vector<double>& loopMs, std::vector<double>& globalBaMs,
                std::vector<std::pair<double, double>>& loops) {
  if (!tracker.loopDue()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  LoopWork loop;
  tracker.prepareLoop(loop);
  runLoop(loop, cam, invSigma2);
  if (loop.verified && tracker.prepareLoopCorrection(loop)) runLoop(loop, cam, invSigma2);  // as the tasks do
  const bool closed = tracker.applyLoop(loop);
  loopMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  const LoopReport& r = loop.report;
  if (!closed) {
    std::printf(
        "%.3f loop candidate for keyframe %d rejected: %d candidates, best %d word matches, %d RANSAC inliers, %d "
        "inliers\n",
        stamp, r.keyframe, r.candidates, r.wordMatches, r.ransacInliers, r.inliers);
    return false;
  }
  std::printf(
      "%.3f loop closed: keyframe %d with keyframe %d, %d inliers; the map had drifted %.3f m and %.1f deg; "
      "verification %.1f ms, essential graph %.1f ms (%d iterations)\n",
      stamp, r.keyframe, r.loopKeyframe, r.inliers, r.correctionMetres, r.correctionRadians * 180 / M_PI, r.verifyMs,
      r.optimiseMs, r.poseGraph.iterations);
  loops.emplace_back(tracker.map().keyframe(r.keyframe).stamp, tracker.map().keyframe(r.loopKeyframe).stamp);
  const auto t1 = std::chrono::steady_clock::now();
  GlobalBaWork ba;
  tracker.prepareGlobalBa(ba);
  // In the loop task's slices, as on the robot (its budget in the task table).
  const double slice = globalBaSliceMillis(explorb::rt::toMillis(explorb::app::table::budgetOf("loop_closing")));
  while (!runGlobalBa(ba, cam, adjuster, slice)) {
  }
  tracker.applyGlobalBa(ba);
  globalBaMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
  std::printf("%.3f global BA: %zu keyframes, %zu points, %d iterations in %d slices, %.1f ms\n", stamp, ba.cams.size(),
              ba.pts.size(), ba.report.iterations, ba.slices, globalBaMs.back());
  return true;
}

// Runs the SLAM over the folder; the tracked poses (camera to world), or an error.
std::variant<SlamRun, std::string> runSlam(const std::string& dir, const RunOptions& ro) {
  auto loaded = tum::loadDataset(dir);
  if (auto* e = std::get_if<std::string>(&loaded)) return *e;
  const tum::Dataset& ds = std::get<tum::Dataset>(loaded);
  const std::optional<tum::Intrinsics> k = ro.intrinsics ? ro.intrinsics : ds.intrinsics;
  if (!k) return dir + ": no camera-intrinsics.txt; give --fx --fy --cx --cy";
  const cv::Mat first = cv::imread(ds.frames.front().rgbPath, cv::IMREAD_GRAYSCALE);
  if (first.empty()) return ds.frames.front().rgbPath + ": cannot read the image";
  RgbdCamera cam;
  cam.fx = k->fx;
  cam.fy = k->fy;
  cam.cx = k->cx;
  cam.cy = k->cy;
  cam.bf = ro.robot.camera.baseline * cam.fx;  // the Kinect v1's virtual baseline (TUM: bf = 40 at fx = 525)
  OrbExtractor orb(ro.robot.slam.orb, first.cols, first.rows);
  std::ostringstream settings;
  orb.options().print(settings);
  std::printf("%s", settings.str().c_str());
  Vocabulary vocabulary;
  if (ro.vocabulary != "none") {
    auto loadedVoc = Vocabulary::load(ro.vocabulary);
    if (auto* e = std::get_if<std::string>(&loadedVoc)) return *e;
    vocabulary = std::move(std::get<Vocabulary>(loadedVoc));
  }
  TrackerOptions to;
  to.loopDetection.keyframesAfterLoop = ro.loopAfter;
  Tracker tracker(cam, orb.scales(), orb.invSigma2(), to, ro.vocabulary != "none" ? &vocabulary : nullptr);
  BundleAdjuster adjuster;
  MappingWork work;  // local mapping runs on this thread, after each keyframe (the robot has a task)
  Frame frame;
  SlamRun run;
  std::vector<TrackedFrame> tracked;
  std::vector<double> extractMs, trackMs, mappingMs, detectMs, loopMs, globalBaMs;
  int lost = 0, keyframes = 0, culledPoints = 0, culledKeyframes = 0, staleMapping = 0;
  double maxStep = 0, maxTurn = 0;  // per frame between tracked frames, as tracked
  std::optional<SE3> lastPose;
  std::size_t lastIndex = 0;
  double lastStamp = 0;
  const double t0Stamp = ds.frames.front().rgbStamp;
  for (std::size_t index = 0; index < ds.frames.size(); ++index) {
    const tum::Frame& fr = ds.frames[index];
    bool corrected = false;
    cv::Mat gray = cv::imread(fr.rgbPath, cv::IMREAD_GRAYSCALE);
    cv::Mat depth = cv::imread(fr.depthPath, cv::IMREAD_UNCHANGED);
    if (gray.empty() || depth.empty() || depth.type() != CV_16UC1 || depth.size() != gray.size()) {
      return fr.rgbPath + " / " + fr.depthPath +
             ": cannot read (expected 8-bit colour and 16-bit depth of the same size)";
    }
    if (gray.size() != first.size()) {  // the extractor is sized for the first frame's camera
      return fr.rgbPath + ": " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) + ", expected " +
             std::to_string(first.cols) + "x" + std::to_string(first.rows) + " as the first frame (one camera)";
    }
    const double t = fr.rgbStamp - t0Stamp;
    if (t >= ro.noDepthFrom && t < ro.noDepthTo) depth.setTo(0);  // a depth blackout
    if (t >= ro.blankFrom && t < ro.blankTo) {                    // a blank wall 1.5 m ahead
      gray.setTo(128);
      depth.setTo(static_cast<int>(1.5 * ds.depthFactor));
    }
    const auto t0 = std::chrono::steady_clock::now();
    buildFrame(orb, gray, depth, ds.depthFactor, fr.rgbStamp, frame);
    const auto t1 = std::chrono::steady_clock::now();
    const TrackingResult r = tracker.track(frame);
    const auto t2 = std::chrono::steady_clock::now();
    if (r.state == TrackingState::Ok) {  // relative to its reference keyframe as tracked (a keyframe: to itself)
      const int ref = tracker.referenceKeyframe();
      tracked.push_back({fr.rgbStamp, ref, frame.Tcw * tracker.map().keyframe(ref).Tcw.inverse()});
    }
    extractMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    trackMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    if (r.keyframe) {
      tracker.prepareMapping(work);
      runMapping(work, cam, orb.scales(), orb.invSigma2(), adjuster, TrackerOptions{}.mapping);
      tracker.applyMapping(work);
      culledPoints += tracker.lastMapping().culledPoints;
      culledKeyframes += tracker.lastMapping().culledKeyframes;
      staleMapping += tracker.lastMapping().stale ? 1 : 0;
      mappingMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t2).count());
      if (ro.vocabulary != "none") detectMs.push_back(tracker.placeCounters().lastDetectionMs);
      corrected = closeLoops(tracker, cam, orb.invSigma2(), adjuster, fr.rgbStamp, loopMs, globalBaMs, run.loops);
    }
    if (ro.verbose) {
      const Vec3 c = frame.Tcw.inverse().translation();
      std::printf("%.3f %s matches %d inliers %d kf %d%s  t %.3f %.3f %.3f\n", fr.rgbStamp, toString(r.state),
                  r.matches, r.inliers, r.keyframe ? 1 : 0, r.relocalised ? " relocalised" : "", c.x(), c.y(), c.z());
    }
    if (r.relocalised && lastPose) {  // how far from the last tracked pose, as a speed: a robot's, or a wild jump
      const double metres = (frame.Tcw.inverse().translation() - lastPose->inverse().translation()).norm();
      const double seconds = fr.rgbStamp - lastStamp;
      std::printf("%.3f relocalised with %d inliers, %.3f m from the last tracked pose %.2f s before (%.3f m/s)\n",
                  fr.rgbStamp, r.inliers, metres, seconds, metres / seconds);
    }
    if (r.state == TrackingState::Ok) {
      if (lastPose) {  // not across a loop correction: it moves the estimate, not the camera
        const SE3 step = frame.Tcw * lastPose->inverse();
        const double frames = static_cast<double>(index - lastIndex);
        maxStep =
            std::max(maxStep, (frame.Tcw.inverse().translation() - lastPose->inverse().translation()).norm() / frames);
        maxTurn = std::max(maxTurn, Eigen::AngleAxisd(step.linear()).angle() / frames);
      }
      lastPose = frame.Tcw;
      lastIndex = index;
      lastStamp = fr.rgbStamp;
    } else {
      ++lost;
    }
    keyframes += r.keyframe ? 1 : 0;
    if (corrected) lastPose.reset();  // the next pose is in the corrected map
  }
  if (ro.truth != nullptr) compareFits(tracker.map(), cam, orb.invSigma2(), adjuster, *ro.truth);
  std::vector<tum::StampedPose>& poses = run.poses;
  for (const TrackedFrame& f : tracked)
    poses.push_back({f.stamp, (f.Tcr * tracker.map().keyframe(f.keyframe).Tcw).inverse()});
  const Percentiles e = percentiles(extractMs), t = percentiles(trackMs), m = percentiles(mappingMs),
                    d = percentiles(detectMs), l = percentiles(loopMs), g = percentiles(globalBaMs);
  const PlaceCounters& pc = tracker.placeCounters();
  const int points = tracker.map().livePoints();
  std::printf(
      "%zu frames: %zu tracked, %d not (LOST or before initialisation); %d keyframes (%d culled), %d map points (%d "
      "culled)\n",
      ds.frames.size(), poses.size(), lost, keyframes, culledKeyframes, points, culledPoints);
  std::printf(
      "loops: %d closed, %d candidates rejected, %d global BAs, %d stale; %d relocalisations in %d LOST frames tried; "
      "%d keyframe windows stale; %d keyframes checked for a loop\n",
      pc.loopsClosed, pc.loopsRejected, pc.globalBas, pc.staleWork, pc.relocalisations, pc.relocalisationAttempts,
      staleMapping, pc.loopQueries);
  std::printf("largest step between tracked frames: %.4f m and %.2f deg per frame\n", maxStep, maxTurn * 180 / M_PI);
  std::printf("timing (ms)      p50      p99      max\n");
  std::printf("  ORB frame  %8.2f %8.2f %8.2f\n", e.p50, e.p99, e.max);
  std::printf("  tracking   %8.2f %8.2f %8.2f\n", t.p50, t.p99, t.max);
  std::printf("  mapping    %8.2f %8.2f %8.2f   (per keyframe: triangulation, local BA, loop detection)\n", m.p50,
              m.p99, m.max);
  std::printf("  detection  %8.2f %8.2f %8.2f   (per keyframe: loop candidates by words)\n", d.p50, d.p99, d.max);
  std::printf("  loop       %8.2f %8.2f %8.2f   (per candidate: verification, essential graph, fusion)\n", l.p50, l.p99,
              l.max);
  std::printf("  global BA  %8.2f %8.2f %8.2f\n", g.p50, g.p99, g.max);
  return run;
}

// A closed loop is true when the ground truth has its two keyframes at one place: camera centres
// within 1.5 m and headings within 30 deg (the views then overlap).
void checkLoops(const std::vector<std::pair<double, double>>& loops, const std::vector<tum::StampedPose>& truth) {
  int correct = 0;
  for (const auto& [k, c] : loops) {
    const tum::StampedPose *a = closest(truth, k), *b = closest(truth, c);
    if (a == nullptr || b == nullptr) continue;
    const double metres = (a->pose.translation() - b->pose.translation()).norm();
    const double degrees = Eigen::AngleAxisd(a->pose.linear().transpose() * b->pose.linear()).angle() * 180 / M_PI;
    correct += metres <= 1.5 && degrees <= 30 ? 1 : 0;
    std::printf("loop %.3f - %.3f: %.2f m and %.1f deg apart in the ground truth\n", k, c, metres, degrees);
  }
  std::printf("loops against the ground truth: %d of %zu true\n", correct, loops.size());
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = explorb::formats::cli;
  const std::vector<std::string> a(argv + 1, argv + argc);
  if (!a.empty() && (a[0] == "--help" || a[0] == "-h")) {  // first only: elsewhere a bad argument
    std::printf("%s", kUsage);
    return 0;
  }
  std::string reference, estimate, dir, out = "trajectory.tum";
  double maxDifference = 0.02;
  bool json = false, verbose = false;
  tum::Intrinsics k;
  int intrinsicFlags = 0;
  RunOptions ro;
  cli::Parser p;
  // An unknown argument and an option without its values, in the same words.
  auto bad = [](const std::string& arg) { return "bad or incomplete argument '" + arg + "'"; };
  for (auto [name, target] : {std::pair{"--fx", &k.fx}, {"--fy", &k.fy}, {"--cx", &k.cx}, {"--cy", &k.cy}}) {
    p.option(name, 1, bad(name), [name, target, &intrinsicFlags](const cli::Values& v) -> std::string {
      const bool focal = name[2] == 'f';  // --fx, --fy: a focal length, > 0
      const std::optional<double> x = focal ? cli::number(v[0], std::numeric_limits<double>::min()) : cli::number(v[0]);
      if (!x) return std::string(name) + (focal ? " expects a number > 0 (pixels)" : " expects a number");
      *target = *x;
      ++intrinsicFlags;
      return "";
    });
  }
  p.text("--ate", reference, bad("--ate"));
  p.text("--traj", estimate, bad("--traj"));
  p.text("--tum", dir, bad("--tum"));
  p.text("--out", out, bad("--out"));
  p.text("--vocabulary", ro.vocabulary, bad("--vocabulary"));
  p.option("--max-difference", 1, bad("--max-difference"), [&maxDifference](const cli::Values& v) -> std::string {
    const std::optional<double> s = cli::number(v[0]);
    if (!s || !(*s > 0 && *s < 10)) return "--max-difference expects seconds in (0, 10)";
    maxDifference = *s;
    return "";
  });
  p.option("--loop-after", 1, bad("--loop-after"), [&ro](const cli::Values& v) -> std::string {
    const std::optional<double> n = cli::wholeNumber(v[0], 1, 1000);
    if (!n) return "--loop-after expects a whole number of keyframes in [1, 1000]";
    ro.loopAfter = static_cast<int>(*n);
    return "";
  });
  for (auto [name, from, to] :
       {std::tuple{"--blank", &ro.blankFrom, &ro.blankTo}, {"--no-depth", &ro.noDepthFrom, &ro.noDepthTo}}) {
    p.option(name, 2, bad(name), [name, from, to](const cli::Values& v) -> std::string {
      const std::optional<double> f = cli::number(v[0]), t = cli::number(v[1]);
      if (!f || !t || !(*f >= 0 && *t > *f)) return std::string(name) + " expects FROM TO seconds with 0 <= FROM < TO";
      *from = *f;
      *to = *t;
      return "";
    });
  }
  p.option("--config", 1, bad("--config"), [&ro](const cli::Values& v) -> std::string {
    auto loaded = explorb::app::loadConfigFile(v[0]);
    if (auto* e = std::get_if<explorb::app::ConfigError>(&loaded)) return e->message;
    ro.robot = std::get<explorb::app::Options>(loaded);
    return "";
  });
  p.flag("--json", json);
  p.flag("--verbose", verbose);
  if (const std::string e = p.parse(a, bad); !e.empty()) return usage(e);
  if (intrinsicFlags != 0 && intrinsicFlags != 4) return usage("give all of --fx --fy --cx --cy, or none");
  if (dir.empty() && (reference.empty() || estimate.empty()))
    return usage("--tum DIR, or --ate GROUNDTRUTH with --traj ESTIMATE");
  if (!dir.empty() && !estimate.empty())
    return usage("--traj is for evaluating an existing trajectory, not with --tum");

  std::vector<tum::StampedPose> truth, est;
  if (!reference.empty()) {  // before the run: a bad file fails at once
    auto ref = tum::readTrajectory(reference);
    if (auto* e = std::get_if<std::string>(&ref)) return fail(*e);
    truth = std::move(std::get<0>(ref));
    ro.truth = &truth;
  }
  std::vector<std::pair<double, double>> loops;
  if (!dir.empty()) {
    ro.intrinsics = intrinsicFlags == 4 ? std::optional<tum::Intrinsics>(k) : std::nullopt;
    ro.verbose = verbose;
    auto ran = runSlam(dir, ro);
    if (auto* e = std::get_if<std::string>(&ran)) return fail(*e);
    est = std::move(std::get<SlamRun>(ran).poses);
    loops = std::move(std::get<SlamRun>(ran).loops);
    if (const std::string e = tum::writeTrajectory(out, est); !e.empty()) return fail(e);
    std::printf("trajectory: %s\n", out.c_str());
  } else {
    auto read = tum::readTrajectory(estimate);
    if (auto* e = std::get_if<std::string>(&read)) return fail(*e);
    est = std::move(std::get<0>(read));
  }
  if (reference.empty()) return 0;
  if (!dir.empty()) checkLoops(loops, truth);
  auto ate = explorb::formats::absoluteTrajectoryError(truth, est, maxDifference);
  if (auto* e = std::get_if<std::string>(&ate)) return fail(*e);
  const explorb::formats::AteResult& r = std::get<explorb::formats::AteResult>(ate);
  if (json) {
    std::printf("{\"pairs\": %zu, \"rmse_m\": %.6f, \"mean_m\": %.6f, \"median_m\": %.6f, \"max_m\": %.6f}\n", r.pairs,
                r.rmse, r.mean, r.median, r.max);
  } else {
    std::printf("ATE over %zu pose pairs: RMSE %.4f m, mean %.4f m, median %.4f m, max %.4f m\n", r.pairs, r.rmse,
                r.mean, r.median, r.max);
  }
  return 0;
}
