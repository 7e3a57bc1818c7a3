#pragma once
// The global bundle adjustment after a loop closure (issue 7; ORB-SLAM2's RunGlobalBundleAdjustment):
// every keyframe and map point of the map, the first keyframe fixed, on the loop task's copy so
// that tracking never waits; interruptible between iterations. The owner merges it with
// map/MapCorrection (keyframes and points made meanwhile follow their parents and reference
// keyframes), unless another correction came first (then the result is stale and dropped).
// Sliced to the loop task's budget: a run stops starting iterations after `sliceMillis` and the
// next run goes on with the same copy, so tracking merges once, when all are done.
#include <atomic>
#include <cstdint>
#include <vector>

#include "firmware_app/slam/map/MapCorrection.hpp"
#include "firmware_app/slam/map/MapSnapshot.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"

namespace explorb::slam {

// Iterations of the global BA. ORB-SLAM2 does 10; after a loop that moved the map by a few
// decimetres the cost is still falling there (the depth-blackout loop of the accuracy test: ATE
// 2.5 cm after 10, 1.9 cm after 30; a 0.58 m blackout drift: 4.4 and 3.3 cm). On the clockwise
// loop, whose turns the images hardly constrain, 30 end at 12.0 cm against 10.0 after 10. The
// runs cost the tracking nothing but one merge.
inline constexpr int kGlobalBaIterations = 30;

struct GlobalBaWork {
  std::uint64_t epoch{0};
  int iterations{kGlobalBaIterations};  // still to do
  int slices{0};                        // runs so far
  std::vector<BaCamera> cams;
  std::vector<int> camKf;
  std::vector<SE3> camThen;  // the poses as copied
  std::vector<BaPoint> pts;
  std::vector<int> ptId;
  std::vector<BaObservation> obs;
  BaReport report;  // over all slices: iterations and millis summed, the first slice's initial cost
};

// How well a set of keyframe poses explains the map's observations, for judging an estimate
// against the ground truth: the keyframes held at `Tcw` (one per keyframe, bad ones ignored), the
// points re-optimised (robust, then without the outliers, as local BA), chi-square per inlier.
// Nearly equal fits for the estimate and the truth mean the images cannot tell them apart.
struct ObservationFit {
  double chi2PerObservation{0};
  int inliers{0}, outliers{0};
};
ObservationFit observationFit(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                              const std::vector<SE3>& Tcw, BundleAdjuster& adjuster);

// ORB-SLAM2's global BA: robust iterations, no second phase; `sliceMillis` per run (0: no limit).
[[nodiscard]] inline BaOptions globalBaOptions(int iterations = kGlobalBaIterations, double sliceMillis = 0) {
  BaOptions o;
  o.iterations = iterations;
  o.refineIterations = 0;
  o.maxMillis = sliceMillis;
  return o;
}
// The slice for a task of `budgetMillis`: three quarters of it. A slice ends only between two
// iterations, when the next one would end after it; the quarter left is the margin for an iteration
// that took longer than the last (1.5 s of loop_closing's 2 s).
[[nodiscard]] constexpr double globalBaSliceMillis(double budgetMillis) { return 0.75 * budgetMillis; }

// The copy of every keyframe and point seen twice: from a snapshot (loop_closing makes it, off
// tracking's thread: 0.6 s on a grown map of 1,286 keyframes and 594k points), or from the map itself.
void prepareGlobalBa(const MapSnapshot& map, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                     GlobalBaWork& w, int iterations = kGlobalBaIterations);
void prepareGlobalBa(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2, GlobalBaWork& w,
                     int iterations = kGlobalBaIterations);
// One slice: robust iterations until w.iterations are done, the cost stops falling, `stop` is
// set or the next one would end after sliceMillis (0: no limit). True when the work is finished.
bool runGlobalBa(GlobalBaWork& w, const RgbdCamera& cam, BundleAdjuster& adjuster, double sliceMillis,
                 const std::atomic<bool>* stop = nullptr);
// Merges the result; returns the keyframes' poses before the merge, empty if it was stale.
std::vector<SE3> applyGlobalBa(Map& map, const GlobalBaWork& w);

}  // namespace explorb::slam
