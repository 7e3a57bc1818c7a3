#pragma once
// Matching by words (ORB-SLAM2's SearchByBoW): the keypoints of keyframe A that see a map point
// against the keypoints of B, a pair compared only when both fall under the same vocabulary node
// (FeatureVector), so that matching two views of a place costs a small fraction of all pairs
// without any pose to project with: what loop verification and relocalisation start from.
#include <opencv2/core.hpp>

#include <functional>
#include <vector>

#include "firmware_app/slam/frame/Frame.hpp"
#include "firmware_app/slam/geometry/RigidAlignment.hpp"
#include "firmware_app/slam/place/Vocabulary.hpp"

namespace explorb::slam {

struct WordMatchOptions {
  int maxDistance{50};  // Hamming, ORB-SLAM2's TH_LOW
  double ratio{0.75};   // best / second best under the node
};

// pointOfB[j]: the map point of A matched to keypoint j of B, -1 = none; each keypoint of B takes
// its closest A keypoint. Returns the number of matched keypoints of B.
int matchByWords(const FeatureVector& wordsA, const cv::Mat& descriptorsA, const std::vector<int>& pointsA,
                 const FeatureVector& wordsB, const cv::Mat& descriptorsB, std::vector<int>& pointOfB,
                 const WordMatchOptions& o = {});

// The geometric check that follows (loop verification, relocalisation): RANSAC on the 3-D-3-D
// pairs of the matched keypoints of f that have a depth, the matched point's world position
// (positionOf; null: unknown, the pair is left out) against the keypoint back-projected, with
// RgbdCamera::depthPointTolerance. ransac.T is f's pose (world to camera); keypoints[n] is the
// keypoint of pair n (ransac.inlier[n]).
struct DepthRansac {
  RigidRansacResult ransac;
  std::vector<int> keypoints;
};
DepthRansac ransacOnDepth(const Frame& f, const std::vector<int>& pointOfKp,
                          const std::function<const Vec3*(int)>& positionOf, const RgbdCamera& cam,
                          const RigidRansacOptions& o);

}  // namespace explorb::slam
