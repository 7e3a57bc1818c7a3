#pragma once
// Culling (ORB-SLAM2's MapPointCulling and KeyFrameCulling, issue 6). Recent points must earn
// their place: a point found in fewer than a quarter of the frames it should have been seen in (in
// the frustum, within its scale range, from its side) is erased. ORB-SLAM2's second rule (too few
// observing keyframes two keyframes after creation) is left out: without point fusion (ORB-SLAM2's
// SearchInNeighbors; loop fusion comes with issue 7) points gain observations only at keyframes,
// and the rule erased 50-75 % of the house map and raised its ATE from 1.4 to 13-15 cm. A keyframe
// whose close points are 90 % seen by at least three other keyframes at the same or a finer scale
// is redundant and erased (never keyframe 0, never the newest). Runs on the map's owner (tracking)
// when a keyframe's mapping work comes back: it is a walk over the local window, no optimisation.
#include <vector>

#include "firmware_app/slam/map/Map.hpp"

namespace explorb::slam {

struct CullingOptions {
  double minFoundRatio{0.25};
  int minVisible{10};         // frames in view before the ratio is judged
  int probationKeyframes{3};  // a point leaves the recent list this many keyframes after its creation
  double redundantShare{0.9};
  int redundantObservers{3};
  double closeDepth{3.0};  // m: only close points decide redundancy (ORB-SLAM2's ThDepth)
};

// Culls the points of `recent` (ids, updated: erased and graduated points leave it) as of keyframe
// `current`; returns how many were erased.
int cullRecentPoints(Map& map, int current, std::vector<int>& recent, const CullingOptions& o = {});

// Culls the redundant keyframes among the covisible ones of `current`; returns how many.
int cullKeyFrames(Map& map, int current, const CullingOptions& o = {});

}  // namespace explorb::slam
