#include "firmware_app/slam/mapping/Culling.hpp"

#include <algorithm>

namespace explorb::slam {

int cullRecentPoints(Map& map, int current, std::vector<int>& recent, const CullingOptions& o) {
  int erased = 0;
  const auto keep = std::remove_if(recent.begin(), recent.end(), [&](int id) {
    const MapPoint& p = map.point(id);
    if (p.bad) return true;
    const int age = current - p.firstKeyframe;
    if (p.visible >= o.minVisible && static_cast<double>(p.found) < o.minFoundRatio * static_cast<double>(p.visible)) {
      map.erasePoint(id);
      ++erased;
      return true;
    }
    return age >= o.probationKeyframes;
  });
  recent.erase(keep, recent.end());
  return erased;
}

int cullKeyFrames(Map& map, int current, const CullingOptions& o) {
  int culled = 0;
  for (int k : map.covisible(current, 1000)) {
    const KeyFrame& kf = map.keyframe(k);
    if (k == 0 || k == current || kf.bad) continue;
    int close = 0, redundant = 0;
    for (std::size_t i = 0; i < kf.points.size(); ++i) {
      const int p = kf.points[i];
      const float d = kf.features->depth[i];
      if (p < 0 || d <= 0 || static_cast<double>(d) > o.closeDepth) continue;
      ++close;
      const MapPoint& mp = map.point(p);
      if (static_cast<int>(mp.observations.size()) <= o.redundantObservers) continue;
      const int level = kf.features->keypoints[i].octave;
      int observers = 0;
      for (const auto& [other, kp] : mp.observations) {
        if (other == k) continue;
        if (map.keyframe(other).features->keypoints[static_cast<std::size_t>(kp)].octave <= level + 1) ++observers;
        if (observers >= o.redundantObservers) break;
      }
      if (observers >= o.redundantObservers) ++redundant;
    }
    if (close > 0 && static_cast<double>(redundant) > o.redundantShare * static_cast<double>(close)) {
      map.eraseKeyFrame(k);
      ++culled;
    }
  }
  return culled;
}

}  // namespace explorb::slam
