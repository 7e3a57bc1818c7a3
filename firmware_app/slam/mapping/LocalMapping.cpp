#include "firmware_app/slam/mapping/LocalMapping.hpp"

#include <unordered_map>

namespace explorb::slam {

LocalBaReport localBundleAdjustment(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                                    BundleAdjuster& adjuster, const LocalBaOptions& o, const std::atomic<bool>* stop) {
  LocalBaReport report;
  std::vector<int> local = map.covisible(keyframe, o.covisibleKeyframes);
  local.push_back(keyframe);
  std::unordered_map<int, int> camIndex;  // keyframe -> index into cams
  std::vector<BaCamera> cams;
  std::vector<int> camKf;
  for (int kf : local) {
    camIndex[kf] = static_cast<int>(cams.size());
    cams.push_back({map.keyframe(kf).Tcw, kf == 0});  // the first keyframe holds the gauge
    camKf.push_back(kf);
  }
  std::unordered_map<int, int> pointIndex;  // map point -> index into pts
  std::vector<BaPoint> pts;
  std::vector<int> ptId;
  for (int kf : local) {
    for (int p : map.keyframe(kf).points) {
      if (p < 0 || map.point(p).bad || pointIndex.count(p) != 0) continue;
      pointIndex[p] = static_cast<int>(pts.size());
      pts.push_back({map.point(p).Xw, false});
      ptId.push_back(p);
    }
  }
  std::vector<BaObservation> obs;
  std::vector<std::pair<int, int>> obsKey;  // (point, keyframe) of each observation
  for (std::size_t i = 0; i < ptId.size(); ++i) {
    for (const auto& [kf, kp] : map.point(ptId[i]).observations) {
      auto c = camIndex.find(kf);
      if (c == camIndex.end()) {  // an observer outside the local window: held fixed
        c = camIndex.emplace(kf, static_cast<int>(cams.size())).first;
        cams.push_back({map.keyframe(kf).Tcw, true});
        camKf.push_back(kf);
        ++report.fixedKeyframes;
      }
      const Frame& f = map.keyframe(kf).frame;
      obs.push_back({c->second, static_cast<int>(i), f.observation(static_cast<std::size_t>(kp), cam, invSigma2), true});
      obsKey.emplace_back(ptId[i], kf);
    }
  }
  report.freeKeyframes = static_cast<int>(local.size());
  report.points = static_cast<int>(pts.size());
  report.observations = static_cast<int>(obs.size());
  if (obs.empty()) return report;
  report.ba = adjuster.optimize(cams, pts, obs, cam, o.ba, stop);
  for (std::size_t c = 0; c < cams.size(); ++c) {
    if (!cams[c].fixed) map.keyframe(camKf[c]).Tcw = cams[c].Tcw;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) map.point(ptId[i]).Xw = pts[i].Xw;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    if (obs[k].inlier) continue;
    map.eraseObservation(obsKey[k].first, obsKey[k].second);
    ++report.removed;
  }
  return report;
}

}  // namespace explorb::slam
