#pragma once
// The global bundle adjustment after a loop closure (issue 7; ORB-SLAM2's RunGlobalBundleAdjustment):
// every keyframe and map point of the map, the first keyframe fixed, on the loop task's copy so
// that tracking never waits; interruptible between iterations. The owner merges it with
// map/MapCorrection (keyframes and points made meanwhile follow their parents and reference
// keyframes), unless another correction came first (then the result is stale and dropped).
// Sliced to the loop task's budget: a run stops starting iterations after `sliceMillis`; the
// owner merges what it did and sends the rest of the iterations again (a fresh copy: keyframes
// made meanwhile join), until ORB-SLAM2's 10 are done.
#include <atomic>
#include <cstdint>
#include <vector>

#include "firmware_app/slam/map/MapCorrection.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"

namespace explorb::slam {

struct GlobalBaWork {
  std::uint64_t epoch{0};
  int iterations{10};  // still to do (this run does at most these)
  std::vector<BaCamera> cams;
  std::vector<int> camKf;
  std::vector<SE3> camThen;  // the poses as copied
  std::vector<BaPoint> pts;
  std::vector<int> ptId;
  std::vector<BaObservation> obs;
  BaReport report;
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
[[nodiscard]] inline BaOptions globalBaOptions(int iterations = 10, double sliceMillis = 0) {
  BaOptions o;
  o.iterations = iterations;
  o.refineIterations = 0;
  o.maxMillis = sliceMillis;
  return o;
}
inline constexpr double kGlobalBaSliceMillis = 1500;  // within loop_closing's 2 s budget

void prepareGlobalBa(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2, int iterations,
                     GlobalBaWork& w);
// w.iterations robust iterations, none started after sliceMillis (0: no limit).
void runGlobalBa(GlobalBaWork& w, const RgbdCamera& cam, BundleAdjuster& adjuster, double sliceMillis = kGlobalBaSliceMillis,
                 const std::atomic<bool>* stop = nullptr);
// Merges the result; returns the keyframes' poses before the merge, empty if it was stale.
std::vector<SE3> applyGlobalBa(Map& map, const GlobalBaWork& w);

}  // namespace explorb::slam
