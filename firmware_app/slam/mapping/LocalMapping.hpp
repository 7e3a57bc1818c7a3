#pragma once
// Local mapping (issue 6, SPEC section 3: one task per keyframe, budget 300 ms): for a new keyframe,
// new map points by triangulation against its covisible keyframes, then a local bundle adjustment
// of the keyframe and its covisible keyframes (free) with the points they see, the other keyframes
// that see those points held fixed, with the project's sparse LM (BundleAdjuster); observations
// that fail the chi-square test are removed. With wheel odometry (optim/OdometryPrior.hpp), each
// keyframe in the window is tied to the keyframe made before it, when that one is in the window
// too, by the odometry between them (a relative-pose term of the BA).
//
// The work is message passing, not shared state: the tracking task, which owns the Map, fills a
// MappingWork with the window as it stands (prepareMapping: copies of poses and points, the
// keyframes' immutable features shared), the local-mapping task runs it on that copy
// (runMapping: it never sees the Map) and the tracking task merges the result back
// (applyMapping), keeping whatever changed in the meantime (a new point is only added where both
// of its keypoints are still free; a point that went bad stays bad).
#include <atomic>
#include <cstdint>
#include <utility>
#include <vector>

#include "firmware_app/slam/map/Map.hpp"
#include "firmware_app/slam/mapping/Triangulation.hpp"
#include "firmware_app/slam/optim/BundleAdjuster.hpp"
#include "firmware_app/slam/optim/OdometryPrior.hpp"

namespace explorb::slam {

struct LocalMappingOptions {
  std::size_t covisibleKeyframes{10};  // the BA window besides the keyframe (and triangulation's neighbours)
  TriangulationOptions triangulation;
  BaOptions ba;
};

struct LocalMappingReport {
  int freeKeyframes{0}, fixedKeyframes{0}, points{0}, observations{0};
  int created{0};                           // new points by triangulation
  int odometryTerms{0};                     // consecutive keyframes tied by the wheel odometry
  int removed{0};                           // observations rejected by the BA (applyMapping: those still present)
  int culledPoints{0}, culledKeyframes{0};  // by the map's owner after the merge (mapping/Culling.hpp)
  bool stale{false};                        // not merged: a loop or a global BA moved the map since the copy
  BaReport ba;
};

struct MappingWork {
  int keyframe{-1};
  std::uint64_t epoch{0};                // the map's (Map::epoch): a window moved by a loop since is not merged
  std::vector<TriangulationView> views;  // views[0]: the keyframe
  std::vector<NewPoint> created;
  // The BA problem: cameras with their keyframe ids, points with their map ids (-1 - n: the n-th
  // created point), observations with their (point id, keyframe) keys.
  std::vector<BaCamera> cams;
  std::vector<int> camKf;
  std::vector<BaPoint> pts;
  std::vector<int> ptId;
  std::vector<BaObservation> obs;
  std::vector<std::pair<int, int>> obsKey;
  std::vector<PoseGraphEdge> odometry;  // between cams indices: the wheel odometry of consecutive keyframes
  LocalMappingReport report;
};

// Tracking side: the window of `keyframe` from the map, into `w` (its buffers are reused).
// `odometry` (may be null): the keyframes' wheel odometry ties consecutive ones.
void prepareMapping(const Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                    const LocalMappingOptions& o, MappingWork& w, const OdometryOptions* odometry = nullptr);
// Local-mapping side: triangulation, then the BA (interruptible between iterations by `stop`).
void runMapping(MappingWork& w, const RgbdCamera& cam, const std::vector<float>& scales,
                const std::vector<float>& invSigma2, BundleAdjuster& adjuster, const LocalMappingOptions& o,
                const std::atomic<bool>* stop = nullptr);
// Tracking side: merges the result into the map; returns the report with `removed` counted.
LocalMappingReport applyMapping(Map& map, const MappingWork& w);

// The three in a row, on one thread (tests, benchmarks).
LocalMappingReport localMapping(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& scales,
                                const std::vector<float>& invSigma2, BundleAdjuster& adjuster,
                                const LocalMappingOptions& o = {});

}  // namespace explorb::slam
