#include "firmware_app/slam/loop/LoopClosing.hpp"

#include <opencv2/core/hal/hal.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "firmware_app/slam/optim/PoseOptimizer.hpp"

namespace explorb::slam {
namespace {

double millisSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

LoopView viewOf(const Map& map, int kf, std::size_t neighbours) {
  const KeyFrame& k = map.keyframe(kf);
  LoopView v;
  v.keyframe = kf;
  v.Tcw = k.Tcw;
  v.features = k.features;
  v.words = k.words;
  v.points = k.points;
  for (int& p : v.points) {
    if (p >= 0 && map.point(p).bad) p = -1;
  }
  v.neighbours = map.covisible(kf, neighbours);
  return v;
}

using Verified = LoopWork::Verified;

// Guided matching: the candidates' neighbourhood's points projected into view f with pose Tcw
// within `radius` px, each into a free keypoint (pointOfKp[j] < 0) with the closest descriptor.
void matchByProjection(const LoopWork& w, const Frame& f, const SE3& Tcw, const RgbdCamera& cam, double radius,
                       const LoopClosingOptions& o, std::vector<int>& pointOfKp) {
  std::vector<int> near;
  std::vector<int> distance(f.size(), 256);
  const std::unordered_set<int> matched(pointOfKp.begin(), pointOfKp.end());
  for (std::size_t n = 0; n < w.localIds.size(); ++n) {
    if (matched.count(w.localIds[n]) != 0) continue;
    const Vec3 Xc = Tcw * w.localXw[n];
    if (Xc.z() < 0.1) continue;
    const Vec3 uvr = cam.project(Xc);
    if (uvr.x() < 0 || uvr.y() < 0 || uvr.x() >= f.width || uvr.y() >= f.height) continue;
    f.grid.near(f.keypoints, uvr.x(), uvr.y(), radius, -1, -1, near);
    int best = 256, bestKp = -1;
    for (int j : near) {
      if (pointOfKp[static_cast<std::size_t>(j)] >= 0) continue;
      const int d = cv::hal::normHamming(w.localDescriptors.ptr<uchar>(static_cast<int>(n)),
                                         f.descriptors.ptr<uchar>(j), f.descriptors.cols);
      if (d < best) {
        best = d;
        bestKp = j;
      }
    }
    if (bestKp < 0 || best > o.projectionDistance || best >= distance[static_cast<std::size_t>(bestKp)]) continue;
    distance[static_cast<std::size_t>(bestKp)] = best;
    pointOfKp[static_cast<std::size_t>(bestKp)] = -2 - static_cast<int>(n);  // claimed, resolved below
  }
  for (int& p : pointOfKp) {
    if (p <= -2) p = w.localIds[static_cast<std::size_t>(-2 - p)];
  }
}

std::optional<Verified> verify(const LoopWork& w, const LoopView& c, const std::unordered_map<int, std::size_t>& local,
                               const RgbdCamera& cam, const std::vector<float>& invSigma2, const LoopClosingOptions& o,
                               LoopReport& r) {
  const Frame& f = *w.current.features;
  std::vector<int> pointOfKp;
  const int wordMatches =
      matchByWords(c.words, c.features->descriptors, c.points, w.current.words, f.descriptors, pointOfKp, o.words);
  r.wordMatches = std::max(r.wordMatches, wordMatches);
  if (wordMatches < o.minWordMatches) return std::nullopt;
  // RANSAC on the pairs with depth: K's camera-frame point against the candidate's world point.
  const DepthRansac depth = ransacOnDepth(
      f, pointOfKp,
      [&](int p) -> const Vec3* {
        const auto it = local.find(p);
        return it == local.end() ? nullptr : &w.localXw[it->second];
      },
      cam, o.ransac);
  const RigidRansacResult& ransac = depth.ransac;
  r.ransacInliers = std::max(r.ransacInliers, ransac.inliers);
  if (!ransac.found) return std::nullopt;
  std::vector<int> kept(pointOfKp.size(), -1);
  for (std::size_t n = 0; n < depth.keypoints.size(); ++n) {
    const auto j = static_cast<std::size_t>(depth.keypoints[n]);
    if (ransac.inlier[n] != 0) kept[j] = pointOfKp[j];
  }
  matchByProjection(w, f, ransac.T, cam, o.projectionRadius, o, kept);
  std::vector<PoseMatch> matches;
  std::vector<int> matchKp;
  for (std::size_t j = 0; j < kept.size(); ++j) {
    if (kept[j] < 0) continue;
    matches.push_back({w.localXw[local.at(kept[j])], f.observation(j, cam, invSigma2), true});
    matchKp.push_back(static_cast<int>(j));
  }
  const PoseResult pose = optimizePose(cam, ransac.T, matches);
  r.inliers = std::max(r.inliers, pose.inliers);
  if (pose.inliers < o.minInliers) return std::nullopt;
  Verified v{0, pose.Tcw, {}};
  for (std::size_t n = 0; n < matches.size(); ++n) {
    if (matches[n].inlier) v.matches.emplace_back(matchKp[n], kept[static_cast<std::size_t>(matchKp[n])]);
  }
  return v;
}

// The verified pose of K against the wheels' motion from the candidate (pose Tcw_c): the whole
// motion by its chi2, and the position on its own.
bool agreesWithOdometry(const SE3& Tcw_c, const SE3& verified, const OdometryStep& odometry,
                        const LoopClosingOptions& o) {
  if (poseGraphEdgeChi2(Tcw_c, verified, {0, 1, odometry.Tij, odometry.information}) > o.odometryGateChi2) return false;
  const SE3 predicted = odometry.Tij.inverse() * Tcw_c;  // Tij = Tcw_c Tcw_K^-1
  const double off = (verified.inverse().translation() - predicted.inverse().translation()).norm();
  return off <= o.odometryGateSigmas * odometry.sigmaTranslation;
}

// The information of an essential-graph edge: rotation weighted like a translation error at 10 m
// (0.01 rad moves a point 10 m away by 0.1 m), so the loop's correction bends the trajectory
// instead of turning the last keyframes (with identity information, as ORB-SLAM2 has it, a
// rotation costs as much as one metre per radian and the new loop edge takes most of it).
Eigen::Matrix<double, 6, 6> edgeInformation() {
  Eigen::Matrix<double, 6, 1> d;
  d << 100, 100, 100, 1, 1, 1;
  return d.asDiagonal();
}

// The essential graph optimised with K's neighbourhood moved to the verified pose and the new
// loop's edges added; the candidate is fixed.
void correct(LoopWork& w, const LoopView& loop, const SE3& verified, const LoopClosingOptions& o) {
  std::unordered_map<int, int> index;
  for (std::size_t v = 0; v < w.graphKf.size(); ++v) index[w.graphKf[v]] = static_cast<int>(v);
  std::vector<SE3> Tcw = w.graphTcw;
  const SE3 move = w.current.Tcw.inverse() * verified;  // T_i' = T_i T_K^-1 T_K'
  for (int kf : w.connected) {
    const auto it = index.find(kf);
    if (it != index.end())
      Tcw[static_cast<std::size_t>(it->second)] =
          orthonormalised(w.graphTcw[static_cast<std::size_t>(it->second)] * move);
  }
  std::vector<PoseGraphEdge> edges;
  for (const auto& [a, b] : w.graphEdges) {
    const int i = index.at(a), j = index.at(b);
    edges.push_back({i, j, w.graphTcw[static_cast<std::size_t>(i)] * w.graphTcw[static_cast<std::size_t>(j)].inverse(),
                     edgeInformation()});
  }
  std::vector<int> loopSide = loop.neighbours;
  loopSide.push_back(loop.keyframe);
  for (int kf : w.connected) {
    const auto ii = index.find(kf);
    if (ii == index.end()) continue;
    for (int other : loopSide) {
      const auto jj = index.find(other);
      if (jj == index.end() || std::find(w.connected.begin(), w.connected.end(), other) != w.connected.end()) continue;
      const auto i = static_cast<std::size_t>(ii->second), j = static_cast<std::size_t>(jj->second);
      edges.push_back({ii->second, jj->second, Tcw[i] * Tcw[j].inverse(), edgeInformation()});
    }
  }
  std::vector<char> fixed(Tcw.size(), 0);
  fixed[static_cast<std::size_t>(index.at(loop.keyframe))] = 1;
  w.report.poseGraph = optimizePoseGraph(Tcw, fixed, edges, o.poseGraph);
  w.corrections.clear();
  for (std::size_t v = 0; v < Tcw.size(); ++v) w.corrections.push_back({w.graphKf[v], w.graphTcw[v], Tcw[v]});
}

}  // namespace

void prepareLoop(const Map& map, int keyframe, const std::vector<int>& candidates, const LoopClosingOptions& o,
                 LoopWork& w, const OdometryOptions* odometry) {
  prepareVerification(map, keyframe, candidates, o, w, odometry);
  (void)prepareCorrection(map, o, w);
}

void prepareVerification(const Map& map, int keyframe, const std::vector<int>& candidates, const LoopClosingOptions& o,
                         LoopWork& w, const OdometryOptions* odometry) {
  w = LoopWork{};
  w.epoch = map.epoch();
  w.current = viewOf(map, keyframe, 0);
  const KeyFrame& current = map.keyframe(keyframe);
  std::vector<char> taken(static_cast<std::size_t>(map.points()), 0);
  for (int c : candidates) {
    w.candidates.push_back(viewOf(map, c, o.loopNeighbours));
    const KeyFrame& kc = map.keyframe(c);
    if (odometry != nullptr && kc.hasOdometry && current.hasOdometry) {
      w.candidates.back().odometry = odometryStep(kc.Twb, current.Twb, std::fabs(current.driven - kc.driven),
                                                  std::fabs(current.turned - kc.turned), *odometry);
    }
    std::vector<int> group = map.covisible(c, o.groupSize);
    group.push_back(c);
    for (int g : group) {
      for (int p : map.keyframe(g).points) {
        if (p < 0 || map.point(p).bad || taken[static_cast<std::size_t>(p)] != 0) continue;
        taken[static_cast<std::size_t>(p)] = 1;
        w.localIds.push_back(p);
        w.localXw.push_back(map.point(p).Xw);
        w.localDescriptors.push_back(map.point(p).descriptor);
      }
    }
  }
}

bool prepareCorrection(const Map& map, const LoopClosingOptions& o, LoopWork& w) {
  const int keyframe = w.current.keyframe;
  w.graphKf.clear();
  w.graphTcw.clear();
  w.graphEdges.clear();
  w.neighbourhood.clear();
  if (keyframe < 0 || map.keyframe(keyframe).bad) return false;
  for (int k = 0; k < map.keyframes(); ++k) {
    const KeyFrame& kf = map.keyframe(k);
    if (kf.bad) continue;
    w.graphKf.push_back(k);
    w.graphTcw.push_back(kf.Tcw);
    if (kf.parent >= 0 && !map.keyframe(kf.parent).bad) w.graphEdges.emplace_back(k, kf.parent);
    for (const auto& [other, shared] : kf.covisibility) {
      if (other < k && shared >= o.strongCovisibility && other != kf.parent && !map.keyframe(other).bad)
        w.graphEdges.emplace_back(k, other);
    }
    for (int other : kf.loops) {
      if (other < k && !map.keyframe(other).bad) w.graphEdges.emplace_back(k, other);
    }
  }
  w.connected = map.covisible(keyframe, map.keyframe(keyframe).covisibility.size());
  w.connected.push_back(keyframe);
  for (int kf : w.connected) w.neighbourhood.push_back(viewOf(map, kf, 0));
  return true;
}

// Fusion: the loop's points into K's neighbourhood at the corrected poses.
void fuse(LoopWork& w, const RgbdCamera& cam, const LoopClosingOptions& o) {
  std::unordered_map<int, const SE3*> corrected;
  for (const KeyFrameCorrection& c : w.corrections) corrected[c.keyframe] = &c.optimised;
  std::vector<int> pointOfKp;
  for (const LoopView& v : w.neighbourhood) {
    const auto it = corrected.find(v.keyframe);
    if (it == corrected.end()) continue;
    pointOfKp.assign(v.points.size(), -1);
    matchByProjection(w, *v.features, *it->second, cam, o.fusionRadius, o, pointOfKp);
    for (std::size_t j = 0; j < pointOfKp.size(); ++j) {
      if (pointOfKp[j] >= 0 && pointOfKp[j] != v.points[j])
        w.fusion.push_back({v.keyframe, static_cast<int>(j), pointOfKp[j]});
    }
  }
}

void runLoop(LoopWork& w, const RgbdCamera& cam, const std::vector<float>& invSigma2, const LoopClosingOptions& o) {
  if (!w.verified) {
    const auto t0 = std::chrono::steady_clock::now();
    w.report = {};
    w.report.keyframe = w.current.keyframe;
    w.report.candidates = static_cast<int>(w.candidates.size());
    std::unordered_map<int, std::size_t> local;
    for (std::size_t n = 0; n < w.localIds.size(); ++n) local.emplace(w.localIds[n], n);
    for (std::size_t n = 0; n < w.candidates.size() && !w.verified; ++n) {
      const LoopView& c = w.candidates[n];
      std::optional<Verified> v = verify(w, c, local, cam, invSigma2, o, w.report);
      if (!v) continue;
      if (c.odometry && !agreesWithOdometry(c.Tcw, v->Tcw, *c.odometry, o)) {
        ++w.report.refusedByOdometry;
        continue;
      }
      v->candidate = n;
      w.verified = std::move(v);
    }
    w.report.verifyMs = millisSince(t0);
  }
  if (!w.verified || w.graphKf.empty()) return;  // refused, or the correction's copy is still to come
  const auto t1 = std::chrono::steady_clock::now();
  const LoopView& c = w.candidates[w.verified->candidate];
  const SE3& Tcw = w.verified->Tcw;
  w.report.closed = true;
  w.report.loopKeyframe = c.keyframe;
  w.report.correctionMetres = (w.current.Tcw.inverse().translation() - Tcw.inverse().translation()).norm();
  w.report.correctionRadians = Eigen::AngleAxisd(w.current.Tcw.linear() * Tcw.linear().transpose()).angle();
  w.fusion.clear();
  for (const auto& [kp, point] : w.verified->matches) w.fusion.push_back({w.current.keyframe, kp, point});
  correct(w, c, Tcw, o);
  fuse(w, cam, o);
  w.report.fused = static_cast<int>(w.fusion.size());
  w.report.optimiseMs = millisSince(t1);
}

std::vector<SE3> applyLoop(Map& map, const LoopWork& w) {
  if (!w.report.closed || w.epoch != map.epoch()) return {};
  std::vector<SE3> before = applyCorrection(map, w.corrections);
  for (const LoopWork::Fusion& f : w.fusion) {
    if (map.point(f.point).bad || map.keyframe(f.keyframe).bad) continue;
    const int p = map.keyframe(f.keyframe).points[static_cast<std::size_t>(f.keypoint)];
    if (p == f.point) continue;
    if (p >= 0) {
      map.replacePoint(p, f.point);
    } else {
      map.addObservation(f.point, f.keyframe, f.keypoint);
    }
  }
  map.addLoopEdge(w.current.keyframe, w.report.loopKeyframe);
  return before;
}

}  // namespace explorb::slam
