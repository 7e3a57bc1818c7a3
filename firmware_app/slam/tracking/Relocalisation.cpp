// Relocalisation (issue 7; ORB-SLAM2's Relocalization with the point depths instead of EPnP):
// the keyframes whose words look most like the LOST frame (loop/LoopDetector.hpp's candidate
// groups), for each in turn: matching by words between its map points and the frame's keypoints;
// RANSAC on the 3-D-3-D pairs (map point against the keypoint's depth) for the frame's pose;
// motion-only BA; then the local map around that keyframe is searched and the pose optimised
// again, accepted with ORB-SLAM2's 50 inliers and only as a physically possible step from the
// last tracked pose (the bound grows with the frames spent LOST: never a wild jump) and, with
// wheel odometry, only where the dead reckoning's gate allows: aisles of alike shelves offer
// places that pass every visual test, the wheels know which of them the robot drove to.
#include <algorithm>

#include "firmware_app/slam/loop/WordMatching.hpp"
#include "firmware_app/slam/tracking/Tracker.hpp"

namespace explorb::slam {

int Tracker::relocalise(Frame& f) {
  if (vocabulary_ == nullptr || database_.size() == 0) return 0;
  ++place_.relocalisationAttempts;
  vocabulary_->transform(f.descriptors, frameBow_, &frameWords_);
  const std::vector<int> candidates = relocalisationCandidates(map_, database_, frameBow_, o_.loopDetection);
  const int keepReference = referenceKf_;
  for (std::size_t n = 0; n < candidates.size() && n < o_.relocalisationCandidates; ++n) {
    const KeyFrame& kf = map_.keyframe(candidates[n]);
    keyframePoints_ = kf.points;
    for (int& p : keyframePoints_) {
      if (p >= 0 && map_.point(p).bad) p = -1;
    }
    if (matchByWords(kf.words, kf.features->descriptors, keyframePoints_, frameWords_, f.descriptors, pointOfKp_) < 15)
      continue;
    RigidRansacOptions ro;
    ro.minInliers = 10;
    ro.minThickness = 0.1;  // not all on the floor: see RigidRansacOptions
    const DepthRansac depth = ransacOnDepth(
        f, pointOfKp_, [&](int p) { return &map_.point(p).Xw; }, cam_, ro);
    const RigidRansacResult& ransac = depth.ransac;
    if (!ransac.found) continue;
    matched_.assign(f.size(), -1);
    matchDistance_.assign(f.size(), 256);
    for (std::size_t k = 0; k < depth.keypoints.size(); ++k) {
      if (ransac.inlier[k] == 0) continue;
      const auto j = static_cast<std::size_t>(depth.keypoints[k]);
      matched_[j] = pointOfKp_[j];
      matchDistance_[j] = 0;  // kept against the projection search
    }
    f.Tcw = ransac.T;
    if (optimize(f, nullptr) < 10) continue;
    referenceKf_ = candidates[n];
    collectLocalPoints();
    searchByProjection(f, 2 * o_.refineRadius, true);
    const int inliers = optimize(f, nullptr);  // no odometry prior: the pose comes from the place
    if (inliers >= o_.relocalisationInliers && plausible(f, nullptr)) {
      if (plausible(f, framePrior_)) {
        ++place_.relocalisations;
        return inliers;
      }
      ++place_.refusedByOdometry;
    }
    referenceKf_ = keepReference;
  }
  return 0;
}

}  // namespace explorb::slam
