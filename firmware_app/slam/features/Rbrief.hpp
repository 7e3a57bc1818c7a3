#pragma once
// The two per-keypoint computations of ORB (Rublee et al., "ORB: an efficient alternative to SIFT or
// SURF", ICCV 2011): the orientation by the intensity centroid of a circular patch, and the rotated
// BRIEF descriptor (256 intensity comparisons steered by that orientation). Both read pixels only;
// neither allocates.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace explorb::slam {

inline constexpr int kDescriptorBytes = 32;  // 256 bits
// Farthest pixel a descriptor reads from its keypoint: the pattern lies in [-13, 13]^2, so a rotated
// point is at most 13 * sqrt(2) = 18.4 px away, 18 after rounding. Keypoints must be at least this far
// from the image border.
inline constexpr int kDescriptorRadius = 18;

// The disc of a given radius as row half-widths, and the orientation measured over it.
class CircularPatch {
 public:
  // radius >= 1. Row v (|v| <= radius) spans u in [-halfWidth(v), halfWidth(v)]: the pixels whose
  // centre lies within radius + 0.5 of the keypoint.
  explicit CircularPatch(int radius);

  [[nodiscard]] int radius() const { return radius_; }

  // Direction from p to the intensity centroid of the disc centred at p, in degrees in [0, 360),
  // measured like OpenCV's cv::KeyPoint::angle: atan2(m01, m10) in image coordinates (x right, y down).
  // p must be at least radius() from every border of `image` (CV_8UC1).
  [[nodiscard]] float orientationDeg(const cv::Mat& image, cv::Point p) const;

 private:
  int radius_;
  std::vector<int> halfWidth_;  // index v = 0..radius
};

// Writes kDescriptorBytes bytes to `out`: bit k of byte j is 1 when, with the pattern pair 8j + k
// rotated by angleDeg about p, the first point is darker than the second in `smoothed` (CV_8UC1,
// already low-pass filtered). Same pattern, bit order, rotation and rounding as OpenCV's ORB, so
// the descriptors are interchangeable with cv::ORB's. p must be kDescriptorRadius from the borders.
void computeRbrief(const cv::Mat& smoothed, cv::Point p, float angleDeg, std::uint8_t* out);

}  // namespace explorb::slam
