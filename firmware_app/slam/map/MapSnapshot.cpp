#include "firmware_app/slam/map/MapSnapshot.hpp"

namespace explorb::slam {

std::shared_ptr<const MapSnapshot> takeSnapshot(const Map& map) {
  auto s = std::make_shared<MapSnapshot>();
  takeSnapshot(map, *s);
  return s;
}

void takeSnapshot(const Map& map, MapSnapshot& s) {
  s.version = map.version();
  s.epoch = map.epoch();
  std::size_t n = 0;
  for (int k = 0; k < map.keyframes(); ++k) {
    const KeyFrame& kf = map.keyframe(k);
    if (kf.bad) continue;
    if (n == s.keyframes.size()) s.keyframes.emplace_back();
    MapSnapshot::KeyFrameView& v = s.keyframes[n++];
    v.id = kf.id;
    v.stamp = kf.stamp;
    v.Tcw = kf.Tcw;
    v.parent = kf.parent;
    v.features = kf.features;
    v.points.assign(kf.points.begin(), kf.points.end());
  }
  s.keyframes.resize(n);
  std::size_t observations = 0;
  for (int p = 0; p < map.points(); ++p) observations += map.point(p).bad ? 0 : map.point(p).observations.size();
  s.observations.clear();
  s.observations.reserve(observations);
  s.points.resize(static_cast<std::size_t>(map.points()));
  for (int p = 0; p < map.points(); ++p) {
    const MapPoint& mp = map.point(p);
    MapSnapshot::PointView& v = s.points[static_cast<std::size_t>(p)];
    if (mp.bad) {
      v = {};
      continue;
    }
    v = {mp.Xw, static_cast<std::uint32_t>(s.observations.size()), static_cast<std::uint32_t>(mp.observations.size())};
    s.observations.insert(s.observations.end(), mp.observations.begin(), mp.observations.end());
  }
}

SnapshotPool::SnapshotPool(std::size_t slots) {
  slots_.reserve(slots);
  for (std::size_t i = 0; i < slots; ++i) slots_.push_back(std::make_shared<Slot>());
}

SnapshotPool::Ptr SnapshotPool::take(const Map& map) {
  for (const std::shared_ptr<Slot>& slot : slots_) {
    if (slot->held.load(std::memory_order_acquire)) continue;  // the last reader's release: its reads are done
    slot->held.store(true, std::memory_order_relaxed);
    takeSnapshot(map, slot->snapshot);
    return {&slot->snapshot, [keep = slot](const MapSnapshot*) { keep->held.store(false, std::memory_order_release); }};
  }
  return takeSnapshot(map);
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
