#include "firmware_app/slam/tracking/Tracker.hpp"

#include <opencv2/core/hal/hal.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace explorb::slam {

const char* toString(TrackingState s) noexcept {
  switch (s) {
    case TrackingState::NotInitialized:
      return "not initialised";
    case TrackingState::Ok:
      return "OK";
    case TrackingState::Lost:
      return "LOST";
  }
  return "?";
}

Tracker::Tracker(const RgbdCamera& cam, std::vector<float> scales, std::vector<float> invSigma2,
                 const TrackerOptions& o, const Vocabulary* vocabulary)
    : cam_(cam),
      scales_(std::move(scales)),
      invSigma2_(std::move(invSigma2)),
      o_(o),
      map_(scales_.size() > 1 ? static_cast<double>(scales_[1]) : 1.2, static_cast<int>(scales_.size())),
      vocabulary_(vocabulary),
      detector_(o.loopDetection) {}

void Tracker::initialize(Frame& f) {
  int withDepth = 0;
  for (float d : f.depth) withDepth += d > 0 ? 1 : 0;
  if (withDepth < o_.initialPoints) return;
  f.Tcw = SE3::Identity();
  matched_.assign(f.size(), -1);
  insertKeyframe(f);
  recentPoints_.clear();  // the first map is taken as it is (ORB-SLAM2 does not cull it either)
  lastTcw_ = f.Tcw;
  state_ = TrackingState::Ok;
}

void Tracker::collectLocalPoints() {
  localPoints_.clear();
  map_.covisible(referenceKf_, o_.localKeyframes, localKeyframes_);
  localKeyframes_.push_back(referenceKf_);
  for (int k = map_.keyframes() - 1; k >= 0 && k >= map_.keyframes() - 3; --k)
    localKeyframes_.push_back(k);  // the newest, too
  ++searchStamp_;
  for (int k : localKeyframes_) {
    for (int p : map_.keyframe(k).points) {
      if (p < 0) continue;
      MapPoint& mp = map_.point(p);
      if (mp.bad || mp.lastSearchFrame == searchStamp_) continue;
      mp.lastSearchFrame = searchStamp_;
      localPoints_.push_back(p);
    }
  }
}

int Tracker::searchByProjection(const Frame& f, double radius, bool countVisible) {
  int count = 0;
  const Vec3 centre = f.Tcw.inverse().translation();
  for (int p : localPoints_) {
    MapPoint& mp = map_.point(p);
    const Vec3 Xc = f.Tcw * mp.Xw;
    if (Xc.z() < 0.1) continue;
    const Vec3 uvr = cam_.project(Xc);
    if (uvr.x() < 0 || uvr.y() < 0 || uvr.x() >= f.width || uvr.y() >= f.height) continue;
    // ORB-SLAM2's frustum test: within the point's scale range and seen from its side (60 deg).
    const Vec3 ray = mp.Xw - centre;
    const double distance = ray.norm();
    if (distance < 0.8 * mp.minDistance || distance > 1.2 * mp.maxDistance || ray.dot(mp.normal) < 0.5 * distance)
      continue;
    if (countVisible) ++mp.visible;
    const int level = map_.predictLevel(mp, distance);
    const double r = radius * static_cast<double>(scales_[static_cast<std::size_t>(level)]);
    f.grid.near(f.keypoints, uvr.x(), uvr.y(), r, std::max(0, level - 1), level + 1, candidates_);
    int best = 256, second = 256, bestIdx = -1;
    for (int i : candidates_) {
      if (f.depth[static_cast<std::size_t>(i)] > 0) {  // the stereo coordinate must agree too
        const double ur = static_cast<double>(f.keypoints[static_cast<std::size_t>(i)].pt.x) -
                          cam_.bf / static_cast<double>(f.depth[static_cast<std::size_t>(i)]);
        if (std::fabs(ur - uvr.z()) > r) continue;
      }
      const int d = cv::hal::normHamming(mp.descriptor.ptr<uchar>(), f.descriptors.ptr<uchar>(i), f.descriptors.cols);
      if (d < best) {
        second = best;
        best = d;
        bestIdx = i;
      } else if (d < second) {
        second = d;
      }
    }
    if (bestIdx < 0 || best > o_.maxDistance || best > o_.ratio * second) continue;
    const auto b = static_cast<std::size_t>(bestIdx);
    if (matched_[b] >= 0 && matchDistance_[b] <= best) continue;  // the keypoint has a better point already
    if (matched_[b] < 0) ++count;
    matched_[b] = p;
    matchDistance_[b] = best;
  }
  return count;
}

int Tracker::optimize(Frame& f, const PosePrior* prior) {
  poseMatches_.clear();
  poseMatchKeypoint_.clear();
  for (std::size_t i = 0; i < matched_.size(); ++i) {
    if (matched_[i] < 0) continue;
    poseMatches_.push_back({map_.point(matched_[i]).Xw, f.observation(i, cam_, invSigma2_), true});
    poseMatchKeypoint_.push_back(static_cast<int>(i));
  }
  if (poseMatches_.size() < 10) return 0;
  const PoseResult r = optimizePose(cam_, f.Tcw, poseMatches_, {}, prior);
  f.Tcw = r.Tcw;
  for (std::size_t k = 0; k < poseMatches_.size(); ++k) {
    if (!poseMatches_[k].inlier) matched_[static_cast<std::size_t>(poseMatchKeypoint_[k])] = -1;
  }
  return r.inliers;
}

bool Tracker::needKeyframe(const Frame& f, int inliers) const {
  const KeyFrame& ref = map_.keyframe(referenceKf_);
  // ORB-SLAM2's nRefMatches: the reference keyframe's points seen by at least 3 keyframes (as many
  // as there are while the map is younger). With one keyframe every point counts, so a second
  // keyframe comes as soon as tracking has lost a quarter of them.
  const std::size_t minObservations = static_cast<std::size_t>(std::min(map_.keyframes(), 3));
  int refPoints = 0;
  for (int p : ref.points) refPoints += p >= 0 && map_.point(p).observations.size() >= minObservations ? 1 : 0;
  int trackedClose = 0, untrackedClose = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.depth[i] <= 0 || static_cast<double>(f.depth[i]) > o_.closeDepth) continue;
    (matched_[i] >= 0 ? trackedClose : untrackedClose)++;
  }
  const bool needClose = trackedClose < 100 && untrackedClose > 70;
  const bool timeUp = frameIndex_ - lastKfFrame_ >= o_.maxFramesBetweenKeyframes;
  // Mapping runs inline here, so it is always "idle": ORB-SLAM2's c1b holds every frame.
  return (inliers < 0.75 * refPoints || needClose || timeUp) && inliers > 15;
}

bool Tracker::bridgeable(const Frame& f) const {
  const OdometryOptions& o = o_.odometry;
  if (framePrior_ == nullptr || mappingOut_ || o.bridgePoints <= 0) return false;
  if (state_ == TrackingState::Ok && coasted_ < o.bridgeAfterFrames) return false;
  if (driven_ > o.bridgeDriven || turned_ > o.bridgeTurned) return false;
  int close = 0;
  for (float d : f.depth) close += d > 0 && static_cast<double>(d) <= o_.closeDepth ? 1 : 0;
  return close >= o.bridgePoints;
}

void Tracker::insertKeyframe(const Frame& f) {
  const int kf = map_.addKeyFrame(f, matched_);
  if (haveTwb_) {
    KeyFrame& k = map_.keyframe(kf);
    k.hasOdometry = true;
    k.Twb = Twb_;
    k.driven = drivenTotal_;
    k.turned = turnedTotal_;
  }
  // Map points for the close keypoints that tracked nothing (at least the 100 nearest).
  std::vector<std::pair<float, int>> fresh;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (matched_[i] < 0 && f.depth[i] > 0) fresh.emplace_back(f.depth[i], static_cast<int>(i));
  }
  std::sort(fresh.begin(), fresh.end());
  const SE3 Twc = f.Tcw.inverse();
  for (std::size_t n = 0; n < fresh.size(); ++n) {
    if (static_cast<double>(fresh[n].first) > o_.closeDepth && n >= 100) break;
    const cv::KeyPoint& k = f.keypoints[static_cast<std::size_t>(fresh[n].second)];
    recentPoints_.push_back(
        map_.addPoint(Twc * cam_.unproject(k.pt.x, k.pt.y, static_cast<double>(fresh[n].first)), kf, fresh[n].second));
  }
  referenceKf_ = kf;
  lastKfFrame_ = frameIndex_;
  if (vocabulary_ != nullptr) {
    KeyFrame& k = map_.keyframe(kf);
    vocabulary_->transform(k.features->descriptors, k.bow, &k.words);
    database_.add(kf, k.bow);
  }
}

void Tracker::prepareMapping(MappingWork& w) {
  slam::prepareMapping(map_, referenceKf_, cam_, invSigma2_, o_.mapping, w, &o_.odometry);
  mappingOut_ = true;
}

void Tracker::applyMapping(const MappingWork& w) {
  const int before = map_.points();
  lastMapping_ = slam::applyMapping(map_, w);
  for (int p = before; p < map_.points(); ++p) recentPoints_.push_back(p);  // the triangulated ones
  lastMapping_.culledPoints = cullRecentPoints(map_, w.keyframe, recentPoints_, o_.culling);
  lastMapping_.culledKeyframes = cullKeyFrames(map_, w.keyframe, o_.culling);
  mappingOut_ = false;
  if (vocabulary_ != nullptr && !loopOut_ && !map_.keyframe(w.keyframe).bad) {
    const auto t0 = std::chrono::steady_clock::now();
    const LoopDetection d = detector_.detect(map_, database_, w.keyframe);
    place_.lastDetectionMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    place_.loopQueries += d.checked ? 1 : 0;
    loopCandidates_ = d.candidates;
    loopKeyframe_ = w.keyframe;
    place_.loopCandidates += loopCandidates_.empty() ? 0 : 1;
  }
  // Back before the next frame (on one thread): the last pose is the keyframe's, adjusted.
  if (w.keyframe == referenceKf_ && lastKfFrame_ == frameIndex_ && lastTrackedFrame_ == frameIndex_) {
    lastTcw_ = map_.keyframe(w.keyframe).Tcw;
  }
}

bool Tracker::plausible(const Frame& f, const PosePrior* prior) const {
  const SE3 step = f.Tcw * lastTcw_.inverse();
  const double frames = std::max(1, frameIndex_ - lastTrackedFrame_);
  if (Eigen::AngleAxisd(step.linear()).angle() > o_.maxStepRotation * frames ||
      step.translation().norm() > o_.maxStepTranslation * frames) {
    return false;
  }
  if (prior == nullptr) return true;
  if (priorChi2(*prior, f.Tcw) > o_.odometry.gateChi2) return false;
  if (referenceKf_ < 0) return true;
  const KeyFrame& k = map_.keyframe(referenceKf_);
  if (k.bad || !k.hasOdometry) return true;
  const PosePrior sinceKeyframe =
      odometryPrior(k.Tcw, k.Twb, Twb_, drivenTotal_ - k.driven, turnedTotal_ - k.turned, o_.odometry);
  return priorChi2(sinceKeyframe, f.Tcw) <= o_.odometry.gateChi2;
}

int Tracker::trackFrom(Frame& f, const SE3& predicted, double radius, int& matches) {
  matched_.assign(f.size(), -1);
  matchDistance_.assign(f.size(), 256);
  f.Tcw = predicted;
  matches = searchByProjection(f, radius);
  if (matches < 20) matches += searchByProjection(f, 2 * radius);
  const int inliers = optimize(f, framePrior_);
  if (plausible(f, framePrior_)) return inliers;
  rejected_ = rejected_ || inliers >= o_.minInliers;
  return 0;
}

void Tracker::takeOdometry(const SE3* Twb) {
  framePrior_ = nullptr;
  haveTwb_ = Twb != nullptr;
  if (Twb == nullptr) return;
  // Path length and rotation, summed frame by frame (a turn and back is not zero): since tracking
  // started (the keyframes') and since the anchor (the prior's). Twb_ is still the last frame's.
  if (odometrySeen_) {
    const SE3 d = Twb_.inverse() * *Twb;
    const double dt = d.translation().norm(), dr = Eigen::AngleAxisd(d.linear()).angle();
    drivenTotal_ += dt;
    turnedTotal_ += dr;
    driven_ += dt;
    turned_ += dr;
  }
  Twb_ = *Twb;
  odometrySeen_ = true;
  if (haveAnchor_) {
    prior_ = odometryPrior(lastTcw_, anchorTwb_, Twb_, driven_, turned_, o_.odometry);
    framePrior_ = &prior_;
  }
}

void Tracker::anchorOdometry() {
  haveAnchor_ = haveTwb_;
  anchorTwb_ = Twb_;
  driven_ = turned_ = 0;
  coasted_ = 0;
}

TrackingResult Tracker::track(Frame& f, const SE3* Twb) {
  TrackingResult r;
  ++frameIndex_;
  rejected_ = false;
  takeOdometry(Twb);
  if (state_ == TrackingState::NotInitialized) {
    initialize(f);
    if (state_ == TrackingState::Ok) anchorOdometry();
    r.state = state_;
    r.keyframe = state_ == TrackingState::Ok;
    return r;
  }
  collectLocalPoints();
  int inliers = 0;
  if (framePrior_ != nullptr) {
    // The odometry's prediction, with a wider window after frames that did not track.
    const double radius = state_ == TrackingState::Ok && coasted_ == 0 ? o_.searchRadius : 2 * o_.searchRadius;
    inliers = trackFrom(f, framePrior_->Tcw, radius, r.matches);
  } else {
    // The motion model first; when it explains the matches poorly (a hand-held camera's jerk, a
    // blurred frame), the last pose with a wider window; the better of the two is kept. Lost: the
    // last good pose only.
    if (state_ == TrackingState::Ok)
      inliers = trackFrom(f, orthonormalised(velocity_ * lastTcw_), o_.searchRadius, r.matches);
    if (state_ != TrackingState::Ok || inliers < o_.minInliers * 3 || inliers < r.matches / 2) {
      const SE3 keepTcw = f.Tcw;
      keepMatched_ = matched_;
      int matches = 0;
      const int still = trackFrom(f, lastTcw_, 2 * o_.searchRadius, matches);
      if (still > inliers) {
        inliers = still;
        r.matches = matches;
      } else {
        f.Tcw = keepTcw;
        matched_.swap(keepMatched_);
      }
    }
  }
  if (state_ == TrackingState::Lost && inliers < o_.minInliers) {
    const int found = relocalise(f);
    if (found > 0) {
      r.relocalised = true;
      r.inliers = found;
      r.state = state_ = TrackingState::Ok;
      for (int p : matched_) {
        if (p >= 0) ++map_.point(p).found;
      }
      velocity_ = SE3::Identity();
      lastTrackedFrame_ = frameIndex_;
      lastTcw_ = f.Tcw;
      anchorOdometry();
      return r;  // no keyframe on the frame that found the map again
    }
  }
  if (inliers >= 10) {  // the local map again, with the refined pose and a tighter window
    r.matches += searchByProjection(f, o_.refineRadius, true);
    inliers = optimize(f, framePrior_);
    if (!plausible(f, framePrior_)) {
      rejected_ = rejected_ || inliers >= o_.minInliers;
      inliers = 0;
    }
  }
  r.inliers = inliers;
  r.rejected = rejected_;
  if (inliers < o_.minInliers) {
    f.Tcw = framePrior_ != nullptr ? framePrior_->Tcw : lastTcw_;  // dead reckoning, or the last tracked pose
    if (bridgeable(f)) {
      matched_.assign(f.size(), -1);  // what the failed search matched is not trusted
      state_ = TrackingState::Ok;
      velocity_ = SE3::Identity();
      lastTrackedFrame_ = frameIndex_;
      lastTcw_ = f.Tcw;
      anchorOdometry();
      insertKeyframe(f);
      r.state = state_;
      r.keyframe = r.bridged = true;
      return r;
    }
    if (framePrior_ != nullptr && state_ == TrackingState::Ok && coasted_ < o_.odometry.coastFrames) {
      ++coasted_;
      r.coasting = true;
    } else {
      if (state_ != TrackingState::Lost) recoveryKf_ = nearbyKeyframeWithMostPoints();
      state_ = TrackingState::Lost;
    }
    r.state = state_;
    return r;
  }
  state_ = TrackingState::Ok;
  for (int p : matched_) {
    if (p >= 0) ++map_.point(p).found;
  }
  // The motion model is a per-frame step: after a frame that did not track, start again from rest.
  velocity_ = lastTrackedFrame_ == frameIndex_ - 1 ? orthonormalised(f.Tcw * lastTcw_.inverse()) : SE3::Identity();
  lastTrackedFrame_ = frameIndex_;
  lastTcw_ = f.Tcw;
  anchorOdometry();
  if (needKeyframe(f, inliers)) {
    if (mappingOut_) {
      r.keyframeWaiting = true;
    } else {
      insertKeyframe(f);
      r.keyframe = true;
    }
  }
  r.state = state_;
  return r;
}

int Tracker::nearbyKeyframeWithMostPoints() const {
  const Vec3 here = lastTcw_.inverse().translation();
  int best = -1, most = 0;
  for (int k = 0; k < map_.keyframes(); ++k) {
    const KeyFrame& kf = map_.keyframe(k);
    if (kf.bad || (kf.Tcw.inverse().translation() - here).norm() > o_.recoveryRadius) continue;
    int points = 0;
    for (int p : kf.points) points += p >= 0 && !map_.point(p).bad ? 1 : 0;
    if (points > most) {
      most = points;
      best = k;
    }
  }
  return best;
}

void Tracker::prepareLoop(LoopWork& w, const LoopClosingOptions& o) {
  slam::prepareVerification(map_, loopKeyframe_, loopCandidates_, o, w, &o_.odometry);
  loopCandidates_.clear();
  loopOut_ = true;
}

bool Tracker::prepareLoopCorrection(LoopWork& w, const LoopClosingOptions& o) {
  if (slam::prepareCorrection(map_, o, w)) return true;
  loopOut_ = false;
  ++place_.loopsRejected;
  return false;
}

bool Tracker::applyLoop(const LoopWork& w) {
  place_.refusedByOdometry += w.report.refusedByOdometry;
  const std::vector<SE3> before = slam::applyLoop(map_, w);
  if (before.empty()) {
    loopOut_ = false;
    (w.report.closed ? place_.staleWork : place_.loopsRejected)++;
    return false;
  }
  lastTcw_ = followKeyframe(lastTcw_, before, map_, referenceKf_);
  detector_.closed(w.current.keyframe);
  ++place_.loopsClosed;
  globalBaDue_ = true;  // the loop stays out until the global BA is merged
  return true;
}

void Tracker::prepareGlobalBa(GlobalBaWork& w) {
  slam::prepareGlobalBa(map_, cam_, invSigma2_, w);
  globalBaTaken();
}

bool Tracker::applyGlobalBa(const GlobalBaWork& w) {
  const std::vector<SE3> before = slam::applyGlobalBa(map_, w);
  loopOut_ = false;  // done (or stale): the loop is in
  if (before.empty()) {
    ++place_.staleWork;
    return false;
  }
  lastTcw_ = followKeyframe(lastTcw_, before, map_, referenceKf_);
  ++place_.globalBas;
  return true;
}

}  // namespace explorb::slam
