#include "firmware_app/slam/map/MapCorrection.hpp"

namespace explorb::slam {

std::vector<SE3> applyCorrection(Map& map, const std::vector<KeyFrameCorrection>& keyframes,
                                 const std::vector<PointCorrection>& points) {
  const auto n = static_cast<std::size_t>(map.keyframes());
  std::vector<SE3> before(n);
  std::vector<char> moved(n, 0);
  for (std::size_t k = 0; k < n; ++k) before[k] = map.keyframe(static_cast<int>(k)).Tcw;
  for (const KeyFrameCorrection& c : keyframes) {
    KeyFrame& kf = map.keyframe(c.keyframe);
    kf.Tcw = orthonormalised(kf.Tcw * c.then.inverse() * c.optimised);
    moved[static_cast<std::size_t>(c.keyframe)] = 1;
  }
  for (std::size_t k = 0; k < n; ++k) {
    KeyFrame& kf = map.keyframe(static_cast<int>(k));
    if (moved[k] != 0 || kf.parent < 0) continue;
    const auto p = static_cast<std::size_t>(kf.parent);
    kf.Tcw = orthonormalised(kf.Tcw * before[p].inverse() * map.keyframe(kf.parent).Tcw);
  }
  std::vector<char> given(static_cast<std::size_t>(map.points()), 0);
  for (const PointCorrection& c : points) {
    map.point(c.point).Xw = c.Xw;
    given[static_cast<std::size_t>(c.point)] = 1;
  }
  for (int p = 0; p < map.points(); ++p) {
    MapPoint& mp = map.point(p);
    if (mp.bad) continue;
    if (given[static_cast<std::size_t>(p)] == 0) {
      const auto r = static_cast<std::size_t>(mp.firstKeyframe);
      mp.Xw = map.keyframe(mp.firstKeyframe).Tcw.inverse() * (before[r] * mp.Xw);
    }
    map.updateNormalAndRange(p);
  }
  map.newEpoch();
  return before;
}

SE3 followKeyframe(const SE3& T, const std::vector<SE3>& before, const Map& map, int kf) {
  return orthonormalised(T * before[static_cast<std::size_t>(kf)].inverse() * map.keyframe(kf).Tcw);
}

}  // namespace explorb::slam
