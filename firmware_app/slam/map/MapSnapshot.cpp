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
  std::size_t observations = 0;
  for (int p = 0; p < map.points(); ++p) observations += map.point(p).bad ? 0 : map.point(p).observations.size();
  s->observations.reserve(observations);
  s->points.resize(static_cast<std::size_t>(map.points()));
  for (int p = 0; p < map.points(); ++p) {
    const MapPoint& mp = map.point(p);
    if (mp.bad) continue;
    s->points[static_cast<std::size_t>(p)] = {mp.Xw, static_cast<std::uint32_t>(s->observations.size()),
                                              static_cast<std::uint32_t>(mp.observations.size())};
    s->observations.insert(s->observations.end(), mp.observations.begin(), mp.observations.end());
  }
  return s;
}

void MapSnapshot::setObservations(const std::vector<std::vector<Observation>>& perPoint) {
  observations.clear();
  for (std::size_t p = 0; p < points.size(); ++p) {
    points[p].first = static_cast<std::uint32_t>(observations.size());
    points[p].count = static_cast<std::uint32_t>(perPoint[p].size());
    observations.insert(observations.end(), perPoint[p].begin(), perPoint[p].end());
  }
}

}  // namespace explorb::slam
