#pragma once
// New map points by triangulation (ORB-SLAM2's CreateNewMapPoints, issue 6): the keypoints of a new
// keyframe that see no map point are matched to the free keypoints of its covisible keyframes along
// the epipolar line, and each match with enough parallax is triangulated and checked (in front of
// both cameras, reprojection within the chi-square bound, distance consistent with both octaves).
// In an RGB-D map this is what maps the far structure beyond the depth range (walls, doors across a
// room): without it only the floor near the robot carries map points.
#include <vector>

#include "firmware_app/slam/map/Map.hpp"

namespace explorb::slam {

struct TriangulationOptions {
  std::size_t neighbours{10};  // covisible keyframes to pair with
  double minBaseline{0.0762};  // m: ORB-SLAM2 skips pairs closer than the (virtual) stereo baseline
  int maxDistance{50};         // Hamming, ORB-SLAM2's TH_LOW
  double ratio{0.8};           // best / second best among the epipolar candidates
  double maxCosParallax{0.9998};
  double chi2Mono{5.991};
  double maxPointDepth{20};  // m
};

// Adds the new points to `map` (observed in both keyframes); returns how many.
int triangulateNewPoints(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& scales,
                         const TriangulationOptions& o = {});

}  // namespace explorb::slam
