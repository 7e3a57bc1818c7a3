#pragma once
// Local mapping's bundle adjustment (issue 6): after a keyframe is inserted, the keyframe and its
// most covisible keyframes (free) and the points they see are optimised together, the other
// keyframes that see those points held fixed, with the project's sparse LM (BundleAdjuster);
// observations that fail the chi-square test are removed from the map. Part 1 runs it on the
// tracking thread right after the keyframe decision (the local-mapping task comes later).
#include <atomic>
#include <vector>

#include "firmware_app/slam/map/Map.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"

namespace explorb::slam {

struct LocalBaOptions {
  std::size_t covisibleKeyframes{10};
  BaOptions ba;
};

struct LocalBaReport {
  int freeKeyframes{0}, fixedKeyframes{0}, points{0}, observations{0}, removed{0};
  BaReport ba;
};

LocalBaReport localBundleAdjustment(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                                    BundleAdjuster& adjuster, const LocalBaOptions& o = {},
                                    const std::atomic<bool>* stop = nullptr);

}  // namespace explorb::slam
