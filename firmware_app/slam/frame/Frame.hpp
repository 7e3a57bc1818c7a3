#pragma once
// One RGB-D frame as the SLAM uses it: ORB keypoints with descriptors, each keypoint's depth
// (metres, 0 = none) and ORB-SLAM2's stereo coordinate u_r = u - bf / d, and a grid of cells for
// searching keypoints near a projected map point. Buffers are reused from frame to frame.
#include <opencv2/core.hpp>

#include <array>
#include <vector>

#include "firmware_app/slam/features/OrbExtractor.hpp"
#include "firmware_app/slam/geometry/RgbdCamera.hpp"
#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::slam {

class FeatureGrid {
 public:
  static constexpr int kCols = 64, kRows = 48;
  void build(const std::vector<cv::KeyPoint>& kps, int width, int height);
  // Indices of keypoints within `radius` px of (u, v) on octaves [minLevel, maxLevel] (-1: any).
  void near(const std::vector<cv::KeyPoint>& kps, double u, double v, double radius, int minLevel, int maxLevel,
            std::vector<int>& out) const;

 private:
  double cellW_{1}, cellH_{1};
  std::array<std::vector<int>, kCols * kRows> cells_;
};

struct Frame {
  double stamp{0};
  int width{0}, height{0};
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;        // N x 32, CV_8UC1
  std::vector<float> depth;   // m per keypoint, 0 = no depth
  FeatureGrid grid;
  SE3 Tcw{SE3::Identity()};

  [[nodiscard]] std::size_t size() const noexcept { return keypoints.size(); }
  // The observation of keypoint i for the residuals: (u, v, u_r) with its octave's information.
  [[nodiscard]] Observation observation(std::size_t i, const RgbdCamera& cam, const std::vector<float>& invSigma2) const;
};

// Fills `f` from a grey image and its registered depth image (CV_16UC1, value / depthFactor = m;
// depths outside [minDepth, maxDepth] are ignored). The depth of a keypoint is read at its pixel.
void buildFrame(OrbExtractor& orb, const cv::Mat& gray, const cv::Mat& depth16, double depthFactor, double stamp, Frame& f,
                double minDepth = 0.3, double maxDepth = 6.0);

}  // namespace explorb::slam
