#pragma once
// The global bundle adjustment after a loop closure (issue 7; ORB-SLAM2's RunGlobalBundleAdjustment):
// every keyframe and map point of the map, the first keyframe fixed, on the loop task's copy so
// that tracking never waits; interruptible between iterations. The owner merges it with
// map/MapCorrection (keyframes and points made meanwhile follow their parents and reference
// keyframes), unless another correction came first (then the result is stale and dropped).
#include <atomic>
#include <cstdint>
#include <vector>

#include "firmware_app/slam/map/MapCorrection.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"

namespace explorb::slam {

struct GlobalBaWork {
  std::uint64_t epoch{0};
  std::vector<BaCamera> cams;
  std::vector<int> camKf;
  std::vector<SE3> camThen;  // the poses as copied
  std::vector<BaPoint> pts;
  std::vector<int> ptId;
  std::vector<BaObservation> obs;
  BaReport report;
};

// ORB-SLAM2's global BA: 10 robust iterations, no second phase.
[[nodiscard]] inline BaOptions globalBaOptions() {
  BaOptions o;
  o.iterations = 10;
  o.refineIterations = 0;
  return o;
}

void prepareGlobalBa(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2, GlobalBaWork& w);
void runGlobalBa(GlobalBaWork& w, const RgbdCamera& cam, BundleAdjuster& adjuster, const BaOptions& o = globalBaOptions(),
                 const std::atomic<bool>* stop = nullptr);
// Merges the result; returns the keyframes' poses before the merge, empty if it was stale.
std::vector<SE3> applyGlobalBa(Map& map, const GlobalBaWork& w);

}  // namespace explorb::slam
