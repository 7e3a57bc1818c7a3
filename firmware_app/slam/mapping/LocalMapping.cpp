#include "firmware_app/slam/mapping/LocalMapping.hpp"

#include <algorithm>

namespace explorb::slam {
namespace {

// Triangulation pairs the keyframe with the BA window's covisible keyframes.
TriangulationOptions triangulationOptions(const LocalMappingOptions& o) {
  TriangulationOptions to = o.triangulation;
  to.neighbours = o.covisibleKeyframes;
  return to;
}

int cameraIndex(const std::vector<int>& camKf, int kf) {
  const auto it = std::find(camKf.begin(), camKf.end(), kf);
  return it == camKf.end() ? -1 : static_cast<int>(it - camKf.begin());
}

// Each free keyframe of the window and the live keyframe made before it, when both have odometry,
// get a relative-pose term. The new keyframe's predecessor joins the window held fixed when it is
// not in it: a keyframe bridged on the odometry (tracking/Tracker.hpp) shares no points with it.
void tieByOdometry(const Map& map, const OdometryOptions& odometry, MappingWork& w) {
  const std::size_t free = w.cams.size();
  for (std::size_t c = 0; c < free; ++c) {
    if (w.cams[c].fixed) continue;
    const KeyFrame& kj = map.keyframe(w.camKf[c]);
    int before = w.camKf[c] - 1;
    while (before >= 0 && map.keyframe(before).bad) --before;
    if (before < 0 || !kj.hasOdometry) continue;
    const KeyFrame& ki = map.keyframe(before);
    if (!ki.hasOdometry || kj.driven - ki.driven > odometry.maxKeyframeGap) continue;
    int i = cameraIndex(w.camKf, before);
    if (i < 0 && c == 0) {
      i = static_cast<int>(w.cams.size());
      w.cams.push_back({ki.Tcw, true});
      w.camKf.push_back(before);
      ++w.report.fixedKeyframes;
    }
    if (i < 0) continue;
    const OdometryStep s = odometryStep(ki.Twb, kj.Twb, kj.driven - ki.driven, kj.turned - ki.turned, odometry);
    w.odometry.push_back({i, static_cast<int>(c), s.Tij, s.information});
  }
  w.report.odometryTerms = static_cast<int>(w.odometry.size());
}

}  // namespace

void prepareMapping(const Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                    const LocalMappingOptions& o, MappingWork& w, const OdometryOptions* odometry) {
  w.keyframe = keyframe;
  w.epoch = map.epoch();
  w.report = {};
  w.created.clear();
  w.cams.clear();
  w.camKf.clear();
  w.pts.clear();
  w.ptId.clear();
  w.obs.clear();
  w.obsKey.clear();
  w.odometry.clear();
  triangulationViews(map, keyframe, triangulationOptions(o), w.views);  // the keyframe first, then its covisible ones
  for (const TriangulationView& v : w.views) {
    w.cams.push_back({v.Tcw, v.keyframe == 0});  // the first keyframe holds the gauge
    w.camKf.push_back(v.keyframe);
  }
  w.report.freeKeyframes = static_cast<int>(w.views.size());
  thread_local std::vector<int> seen;  // per map point: the call it was last added in
  thread_local int calls = 0;
  seen.resize(static_cast<std::size_t>(map.points()), 0);
  const int stamp = ++calls;
  for (const TriangulationView& v : w.views) {
    for (int p : map.keyframe(v.keyframe).points) {
      if (p < 0 || map.point(p).bad || seen[static_cast<std::size_t>(p)] == stamp) continue;
      seen[static_cast<std::size_t>(p)] = stamp;
      w.pts.push_back({map.point(p).Xw, false});
      w.ptId.push_back(p);
    }
  }
  for (std::size_t i = 0; i < w.ptId.size(); ++i) {
    for (const auto& [kf, kp] : map.point(w.ptId[i]).observations) {
      int c = cameraIndex(w.camKf, kf);
      if (c < 0) {  // an observer outside the window: held fixed
        c = static_cast<int>(w.cams.size());
        w.cams.push_back({map.keyframe(kf).Tcw, true});
        w.camKf.push_back(kf);
        ++w.report.fixedKeyframes;
      }
      const Frame& f = *map.keyframe(kf).features;
      w.obs.push_back({c, static_cast<int>(i), f.observation(static_cast<std::size_t>(kp), cam, invSigma2), true});
      w.obsKey.emplace_back(w.ptId[i], kf);
    }
  }
  if (odometry != nullptr) tieByOdometry(map, *odometry, w);
}

void runMapping(MappingWork& w, const RgbdCamera& cam, const std::vector<float>& scales,
                const std::vector<float>& invSigma2, BundleAdjuster& adjuster, const LocalMappingOptions& o,
                const std::atomic<bool>* stop) {
  triangulate(w.views, cam, scales, triangulationOptions(o), w.created);
  w.report.created = static_cast<int>(w.created.size());
  for (std::size_t n = 0; n < w.created.size(); ++n) {  // the new points join the adjustment
    const NewPoint& p = w.created[n];
    const int point = static_cast<int>(w.pts.size());
    w.pts.push_back({p.Xw, false});
    w.ptId.push_back(-1 - static_cast<int>(n));
    for (const auto& [view, kp] : {std::pair{0, p.kp0}, std::pair{p.view, p.kp}}) {
      const TriangulationView& v = w.views[static_cast<std::size_t>(view)];
      w.obs.push_back({view, point, v.features->observation(static_cast<std::size_t>(kp), cam, invSigma2), true});
      w.obsKey.emplace_back(w.ptId.back(), v.keyframe);
    }
  }
  w.report.points = static_cast<int>(w.pts.size());
  w.report.observations = static_cast<int>(w.obs.size());
  if (!w.obs.empty()) {
    w.report.ba = adjuster.optimize(w.cams, w.pts, w.obs, cam, o.ba, stop, w.odometry.empty() ? nullptr : &w.odometry);
  }
}

LocalMappingReport applyMapping(Map& map, const MappingWork& w) {
  LocalMappingReport report = w.report;
  if (w.epoch != map.epoch()) {
    report.stale = true;
    return report;
  }
  for (std::size_t c = 0; c < w.cams.size(); ++c) {
    if (!w.cams[c].fixed) map.keyframe(w.camKf[c]).Tcw = w.cams[c].Tcw;
  }
  for (std::size_t i = 0; i < w.pts.size(); ++i) {
    if (w.ptId[i] < 0 || map.point(w.ptId[i]).bad) continue;
    map.point(w.ptId[i]).Xw = w.pts[i].Xw;
    map.updateNormalAndRange(w.ptId[i]);
  }
  thread_local std::vector<char> rejected;  // per created point: one of its two observations failed
  rejected.assign(w.created.size(), 0);
  for (std::size_t k = 0; k < w.obs.size(); ++k) {
    if (w.obs[k].inlier) continue;
    const auto [point, kf] = w.obsKey[k];
    if (point < 0) {
      rejected[static_cast<std::size_t>(-1 - point)] = 1;
    } else {
      map.eraseObservation(point, kf);
      ++report.removed;
    }
  }
  const std::size_t firstCreated = w.pts.size() - w.created.size();
  for (std::size_t n = 0; n < w.created.size(); ++n) {
    const NewPoint& p = w.created[n];
    const int other = w.views[static_cast<std::size_t>(p.view)].keyframe;
    const bool free = map.keyframe(w.keyframe).points[static_cast<std::size_t>(p.kp0)] < 0 &&
                      map.keyframe(other).points[static_cast<std::size_t>(p.kp)] < 0;
    if (rejected[n] != 0 || !free) continue;
    const int id = map.addPoint(w.pts[firstCreated + n].Xw, w.keyframe, p.kp0);
    map.addObservation(id, other, p.kp);
  }
  return report;
}

LocalMappingReport localMapping(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& scales,
                                const std::vector<float>& invSigma2, BundleAdjuster& adjuster,
                                const LocalMappingOptions& o) {
  MappingWork w;
  prepareMapping(map, keyframe, cam, invSigma2, o, w);
  runMapping(w, cam, scales, invSigma2, adjuster, o);
  return applyMapping(map, w);
}

}  // namespace explorb::slam
