#pragma once
// ORB features for the SLAM front end (issue 6): an image pyramid, FAST corners detected cell by cell
// with a lower threshold where a cell has none, a quadtree that spreads each level's keypoints over
// the image, the intensity-centroid orientation and the rotated BRIEF descriptor. The parameters are
// ORB-SLAM2's (SPEC section 5); the code is this project's own.
//
// Real-time use: construct at start-up for the camera's image size (every buffer is allocated there);
// extract() then reuses them. What still allocates per frame lives inside OpenCV (cv::resize,
// cv::GaussianBlur, cv::FAST: about 140 operator-new calls per frame with OpenCV 4.6) and is counted
// in tests/unit/SlamOrbTest.cpp.
//
// Keypoint response: the FAST corner score (the largest threshold at which the point is still a
// corner), as ORB-SLAM2 uses; Harris scores would cost a 7x7 gradient pass per candidate and only
// decide which keypoint of a quadtree node wins.
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <vector>

namespace explorb::slam {

struct OrbOptions {
  int features{1000};       // keypoints per image, over all levels
  float scaleFactor{1.2F};  // scale between consecutive pyramid levels (> 1)
  int levels{8};            // pyramid levels
  int fastThreshold{20};    // FAST threshold (intensity difference, 1..254)
  int fastMinThreshold{7};  // FAST threshold for cells without a corner at fastThreshold (<= fastThreshold;
                            // equal disables the fallback)
  int cellSize{30};         // side of the detection cells (px, at every level); cells are at most this big
  int edgeThreshold{19};    // no keypoint closer than this to a level's border (px, >= 19 for the descriptor)
  int patchSize{31};        // diameter of the orientation patch (odd, <= 2 * edgeThreshold - 1); also the
                            // keypoint size at level 0

  void print(std::ostream& os) const;
};

class OrbExtractor {
 public:
  // Preallocates the pyramid and every buffer for width x height images.
  // Throws std::invalid_argument for options out of range or an image too small for one level.
  OrbExtractor(const OrbOptions& options, int width, int height);
  ~OrbExtractor();
  OrbExtractor(const OrbExtractor&) = delete;
  OrbExtractor& operator=(const OrbExtractor&) = delete;
  OrbExtractor(OrbExtractor&&) noexcept;
  OrbExtractor& operator=(OrbExtractor&&) noexcept;

  // gray: CV_8UC1 of the constructed size, else std::invalid_argument naming the expected size and type.
  // keypoints: level-0 pixel coordinates, octave = level, size = patchSize * scale, angle in degrees
  // [0, 360) (cv::KeyPoint convention), response = FAST score; ordered by level. descriptors: one
  // 32-byte row (CV_8UC1) per keypoint. Both containers are cleared and refilled; their storage is
  // reused from call to call (the descriptor Mat keeps a capacity of options().features rows).
  void extract(const cv::Mat& gray, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors);

  [[nodiscard]] const std::vector<float>& scales() const;          // scaleFactor^level
  [[nodiscard]] const std::vector<float>& invSigma2() const;       // 1 / scale^2: information weight of an
                                                                   // observation at that octave
  [[nodiscard]] const std::vector<int>& featuresPerLevel() const;  // target count per level (geometric series)
  [[nodiscard]] const OrbOptions& options() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace explorb::slam
