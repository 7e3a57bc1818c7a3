#pragma once
// New map points by triangulation (ORB-SLAM2's CreateNewMapPoints, issue 6): the keypoints of a new
// keyframe that see no map point are matched to the free keypoints of its covisible keyframes along
// the epipolar line, and each match with enough parallax is triangulated and checked (in front of
// both cameras, reprojection within the chi-square bound, distance consistent with both octaves).
// In an RGB-D map this is what maps the far structure beyond the depth range (walls, doors across a
// room): without it only the floor near the robot carries map points.
#include <memory>
#include <vector>

#include "firmware_app/slam/map/Map.hpp"

namespace explorb::slam {

// A keyframe as triangulation sees it: pose, features and which keypoints are still free.
struct TriangulationView {
  int keyframe{-1};
  SE3 Tcw{SE3::Identity()};
  std::shared_ptr<const Frame> features;
  std::vector<char> free;  // per keypoint: sees no map point yet
};

// A new point seen at keypoint kp0 of views[0] and kp of views[view].
struct NewPoint {
  Vec3 Xw{0, 0, 0};
  int kp0{-1}, view{-1}, kp{-1};
};

struct TriangulationOptions {
  std::size_t neighbours{10};  // covisible keyframes to pair with
  double minBaseline{0.0762};  // m: ORB-SLAM2 skips pairs closer than the (virtual) stereo baseline
  int maxDistance{50};         // Hamming, ORB-SLAM2's TH_LOW
  double ratio{0.8};           // best / second best among the epipolar candidates
  double maxCosParallax{0.9998};
  double chi2Mono{5.991};
  double maxPointDepth{20};  // m
};

// The views of `keyframe` (first) and its covisible neighbours, from the map as it stands.
void triangulationViews(const Map& map, int keyframe, const TriangulationOptions& o,
                        std::vector<TriangulationView>& views);

// New points between views[0] and each other view, into `out`; marks the keypoints they take as no
// longer free. Touches no map: the local-mapping task runs it on its own copy of the views.
void triangulate(std::vector<TriangulationView>& views, const RgbdCamera& cam, const std::vector<float>& scales,
                 const TriangulationOptions& o, std::vector<NewPoint>& out);

// All of the above on `map`, adding the new points (observed in both keyframes); returns how many.
int triangulateNewPoints(Map& map, int keyframe, const RgbdCamera& cam, const std::vector<float>& scales,
                         const TriangulationOptions& o = {});

}  // namespace explorb::slam
