#include "firmware_app/slam/loop/GlobalBa.hpp"

namespace explorb::slam {

void prepareGlobalBa(const MapSnapshot& map, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                     GlobalBaWork& w, int iterations) {
  w.epoch = map.epoch;
  w.iterations = iterations;
  w.slices = 0;
  w.cams.clear();
  w.camKf.clear();
  w.camThen.clear();
  w.pts.clear();
  w.ptId.clear();
  w.obs.clear();
  w.report = {};
  // Every keyframe of a snapshot is good, and they come by id: camera c is keyframes[c].
  std::vector<int> camOf(map.keyframes.empty() ? 0 : static_cast<std::size_t>(map.keyframes.back().id) + 1, -1);
  for (const MapSnapshot::KeyFrameView& kf : map.keyframes) {
    camOf[static_cast<std::size_t>(kf.id)] = static_cast<int>(w.cams.size());
    w.cams.push_back({kf.Tcw, kf.id == 0});
    w.camKf.push_back(kf.id);
    w.camThen.push_back(kf.Tcw);
  }
  for (std::size_t p = 0; p < map.points.size(); ++p) {
    const MapSnapshot::PointView& mp = map.points[p];
    if (mp.count < 2) continue;  // erased (no observations), or seen once
    const int point = static_cast<int>(w.pts.size());
    w.pts.push_back({mp.Xw, false});
    w.ptId.push_back(static_cast<int>(p));
    for (const auto& [kf, kp] : map.observationsOf(mp)) {
      const int c = camOf[static_cast<std::size_t>(kf)];
      if (c < 0) continue;
      const Frame& features = *map.keyframes[static_cast<std::size_t>(c)].features;
      w.obs.push_back({c, point, features.observation(static_cast<std::size_t>(kp), cam, invSigma2), true});
    }
  }
}

void prepareGlobalBa(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2, GlobalBaWork& w,
                     int iterations) {
  prepareGlobalBa(*takeSnapshot(map), cam, invSigma2, w, iterations);
}

bool runGlobalBa(GlobalBaWork& w, const RgbdCamera& cam, BundleAdjuster& adjuster, double sliceMillis,
                 const std::atomic<bool>* stop) {
  if (w.obs.empty() || w.iterations <= 0) return true;
  for (BaObservation& o : w.obs) o.inlier = true;  // every slice robust over all, as one run would be
  const BaReport r = adjuster.optimize(w.cams, w.pts, w.obs, cam, globalBaOptions(w.iterations, sliceMillis), stop);
  const bool stopped = stop != nullptr && stop->load(std::memory_order_acquire);
  if (w.slices++ == 0) w.report.initialChi2 = r.initialChi2;
  w.report.iterations += r.iterations;
  w.report.millis += r.millis;
  w.report.finalChi2 = r.finalChi2;
  w.report.inliers = r.inliers;
  w.report.outliers = r.outliers;
  w.report.dimensions = r.dimensions;
  w.report.interrupted = stopped;
  w.iterations -= r.iterations;
  return !r.interrupted || stopped || w.iterations <= 0;
}

ObservationFit observationFit(const Map& map, const RgbdCamera& cam, const std::vector<float>& invSigma2,
                              const std::vector<SE3>& Tcw, BundleAdjuster& adjuster) {
  GlobalBaWork w;
  prepareGlobalBa(map, cam, invSigma2, w, 0);
  for (std::size_t c = 0; c < w.cams.size(); ++c) w.cams[c] = {Tcw[static_cast<std::size_t>(w.camKf[c])], true};
  BaOptions o;
  o.iterations = 10;
  o.refineIterations = 5;
  const BaReport r = adjuster.optimize(w.cams, w.pts, w.obs, cam, o);
  return {r.inliers > 0 ? r.finalChi2 / r.inliers : 0.0, r.inliers, r.outliers};
}

std::vector<SE3> applyGlobalBa(Map& map, const GlobalBaWork& w) {
  if (w.epoch != map.epoch() || w.report.iterations == 0) return {};
  std::vector<KeyFrameCorrection> keyframes;
  for (std::size_t c = 0; c < w.cams.size(); ++c) keyframes.push_back({w.camKf[c], w.camThen[c], w.cams[c].Tcw});
  std::vector<PointCorrection> points;
  for (std::size_t i = 0; i < w.pts.size(); ++i) {
    if (!map.point(w.ptId[i]).bad) points.push_back({w.ptId[i], w.pts[i].Xw});
  }
  return applyCorrection(map, keyframes, points);
}

}  // namespace explorb::slam
