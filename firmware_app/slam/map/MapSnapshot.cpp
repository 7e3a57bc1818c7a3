#include "firmware_app/slam/map/MapSnapshot.hpp"

namespace explorb::slam {

std::shared_ptr<const MapSnapshot> takeSnapshot(const Map& map) {
  auto s = std::make_shared<MapSnapshot>();
  s->version = map.version();
  s->keyframes.reserve(static_cast<std::size_t>(map.keyframes()));
  for (int k = 0; k < map.keyframes(); ++k) {
    const KeyFrame& kf = map.keyframe(k);
    if (kf.bad) continue;
    s->keyframes.push_back({kf.id, kf.stamp, kf.Tcw, kf.parent, kf.features, kf.points});
    for (const auto& [other, weight] : kf.covisibility) {
      if (k < other) s->covisibility.emplace_back(k, other, weight);
    }
  }
  s->points.resize(static_cast<std::size_t>(map.points()));
  for (int p = 0; p < map.points(); ++p) {
    const MapPoint& mp = map.point(p);
    if (mp.bad) continue;
    s->points[static_cast<std::size_t>(p)] = {mp.Xw, mp.observations};
  }
  return s;
}

}  // namespace explorb::slam
