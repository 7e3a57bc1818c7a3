#include "firmware_app/slam/map/Map.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::slam {

int Map::addKeyFrame(const Frame& f, const std::vector<int>& matched) {
  KeyFrame kf;
  kf.id = static_cast<int>(keyframes_.size());
  kf.stamp = f.stamp;
  kf.Tcw = f.Tcw;
  auto features = std::make_shared<Frame>(f);
  features->descriptors = f.descriptors.clone();  // the frame's buffer is reused by the next frame
  kf.features = std::move(features);
  kf.points.assign(f.size(), -1);
  keyframes_.push_back(std::move(kf));
  const int id = keyframes_.back().id;
  for (std::size_t i = 0; i < matched.size(); ++i) {
    if (matched[i] >= 0) addObservation(matched[i], id, static_cast<int>(i));
  }
  KeyFrame& added = keyframes_.back();
  int best = 0;
  for (const auto& [other, w] : added.covisibility) {
    if (w > best) {
      best = w;
      added.parent = other;
    }
  }
  if (added.parent < 0 && id > 0) added.parent = id - 1;  // nothing shared (yet): the previous one
  ++version_;
  return id;
}

int Map::addPoint(const Vec3& Xw, int keyframe, int keypoint) {
  MapPoint p;
  p.Xw = Xw;
  const KeyFrame& kf = keyframes_[static_cast<std::size_t>(keyframe)];
  p.descriptor = kf.features->descriptors.row(keypoint).clone();
  p.octave = kf.features->keypoints[static_cast<std::size_t>(keypoint)].octave;
  p.firstKeyframe = keyframe;
  points_.push_back(std::move(p));
  ++livePoints_;
  const int id = static_cast<int>(points_.size()) - 1;
  addObservation(id, keyframe, keypoint);
  ++version_;
  return id;
}

void Map::addObservation(int point, int keyframe, int keypoint) {
  MapPoint& p = points_[static_cast<std::size_t>(point)];
  KeyFrame& kf = keyframes_[static_cast<std::size_t>(keyframe)];
  if (kf.points[static_cast<std::size_t>(keypoint)] >= 0) return;  // that keypoint already sees a point
  for (const auto& [other, kp] : p.observations) {
    if (other == keyframe) return;  // one observation per keyframe
    ++kf.covisibility[other];
    ++keyframes_[static_cast<std::size_t>(other)].covisibility[keyframe];
  }
  p.observations.emplace_back(keyframe, keypoint);
  kf.points[static_cast<std::size_t>(keypoint)] = point;
  updateNormalAndRange(point);
  ++version_;
}

// ORB-SLAM2's UpdateNormalAndDepth: the mean direction from the observing cameras, and the
// distances at which the first observation's octave maps to the pyramid's finest and coarsest level.
void Map::updateNormalAndRange(int point) {
  MapPoint& p = points_[static_cast<std::size_t>(point)];
  if (p.observations.empty()) return;
  Vec3 sum = Vec3::Zero();
  for (const auto& [kf, kp] : p.observations) {
    (void)kp;
    sum += (p.Xw - keyframes_[static_cast<std::size_t>(kf)].Tcw.inverse().translation()).normalized();
  }
  p.normal = sum.normalized();
  const auto& [kf0, kp0] = p.observations.front();
  const KeyFrame& first = keyframes_[static_cast<std::size_t>(kf0)];
  const double dist = (p.Xw - first.Tcw.inverse().translation()).norm();
  const int level = first.features->keypoints[static_cast<std::size_t>(kp0)].octave;
  p.maxDistance = dist * std::pow(scaleFactor_, level);
  p.minDistance = p.maxDistance / std::pow(scaleFactor_, levels_ - 1);
}

void Map::eraseObservation(int point, int keyframe) {
  MapPoint& p = points_[static_cast<std::size_t>(point)];
  const auto it =
      std::find_if(p.observations.begin(), p.observations.end(), [&](const auto& o) { return o.first == keyframe; });
  if (it == p.observations.end()) return;
  KeyFrame& kf = keyframes_[static_cast<std::size_t>(keyframe)];
  kf.points[static_cast<std::size_t>(it->second)] = -1;
  p.observations.erase(it);
  for (const auto& [other, kp] : p.observations) {
    (void)kp;
    if (--kf.covisibility[other] <= 0) kf.covisibility.erase(other);
    auto& back = keyframes_[static_cast<std::size_t>(other)].covisibility;
    if (--back[keyframe] <= 0) back.erase(keyframe);
  }
  if (p.observations.empty()) markBad(p);
  ++version_;
}

int Map::predictLevel(const MapPoint& p, double distance) const {
  const int level = static_cast<int>(std::ceil(std::log(p.maxDistance / distance) / std::log(scaleFactor_)));
  return std::clamp(level, 0, levels_ - 1);
}

void Map::erasePoint(int point) {
  MapPoint& p = points_[static_cast<std::size_t>(point)];
  while (!p.observations.empty()) eraseObservation(point, p.observations.back().first);
  markBad(p);
  ++version_;
}

void Map::markBad(MapPoint& p) {
  if (!p.bad) --livePoints_;
  p.bad = true;
}

void Map::replacePoint(int from, int to) {
  if (from == to) return;
  const std::vector<std::pair<int, int>> seen = points_[static_cast<std::size_t>(from)].observations;
  erasePoint(from);
  for (const std::pair<int, int>& o : seen) {
    const auto& obs = points_[static_cast<std::size_t>(to)].observations;
    if (std::none_of(obs.begin(), obs.end(), [&](const auto& q) { return q.first == o.first; })) {
      addObservation(to, o.first, o.second);
    }
  }
}

void Map::addLoopEdge(int a, int b) {
  keyframes_[static_cast<std::size_t>(a)].loops.push_back(b);
  keyframes_[static_cast<std::size_t>(b)].loops.push_back(a);
  ++version_;
}

void Map::eraseKeyFrame(int keyframe) {
  KeyFrame& kf = keyframes_[static_cast<std::size_t>(keyframe)];
  if (keyframe == 0 || kf.bad) return;
  for (int p : kf.points) {
    if (p >= 0) eraseObservation(p, keyframe);
  }
  for (KeyFrame& other : keyframes_) {
    if (other.parent == keyframe) other.parent = kf.parent;
  }
  kf.bad = true;
  ++version_;
}

std::vector<int> Map::children(int kf) const {
  std::vector<int> out;
  for (const KeyFrame& k : keyframes_) {
    if (k.parent == kf && !k.bad) out.push_back(k.id);
  }
  return out;
}

void Map::covisible(int kf, std::size_t n, std::vector<int>& out) const {
  thread_local std::vector<std::pair<int, int>> byWeight;
  byWeight.clear();
  for (const auto& [other, w] : keyframes_[static_cast<std::size_t>(kf)].covisibility) byWeight.emplace_back(w, other);
  std::sort(byWeight.begin(), byWeight.end(), std::greater<>());
  out.clear();
  for (std::size_t i = 0; i < byWeight.size() && i < n; ++i) out.push_back(byWeight[i].second);
}

}  // namespace explorb::slam
