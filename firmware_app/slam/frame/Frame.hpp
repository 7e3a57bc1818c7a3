#pragma once
// One RGB-D frame as the SLAM uses it: ORB keypoints with descriptors, each keypoint's depth
// (metres, 0 = none) and ORB-SLAM2's stereo coordinate u_r = u - bf / d, and a grid of cells for
// searching keypoints near a projected map point. Buffers are reused from frame to frame.
#include <opencv2/core.hpp>

#include <vector>

#include "firmware_app/slam/features/OrbExtractor.hpp"
#include "firmware_app/slam/geometry/RgbdCamera.hpp"
#include "firmware_app/slam/optim/Reprojection.hpp"

namespace explorb::slam {

// Keypoints bucketed into kCols x kRows image cells, to find those near a projected map point.
// CSR (counting sort) rather than a vector per cell: index_ holds the keypoint indices sorted by
// cell and cell c owns index_[start_[c], start_[c + 1]), so the object stays small (every KeyFrame
// copies its Frame) and build() reuses the two buffers, allocating nothing once they are big enough.
class FeatureGrid {
 public:
  static constexpr int kCols = 64, kRows = 48, kCells = kCols * kRows;
  // Keypoints outside the image go to the nearest edge cell.
  void build(const std::vector<cv::KeyPoint>& kps, int width, int height);
  // Indices of keypoints within `radius` px of (u, v) on octaves [minLevel, maxLevel] (-1: any),
  // by cell (row-major), ascending within a cell. `kps` must be the keypoints of the last build().
  void near(const std::vector<cv::KeyPoint>& kps, double u, double v, double radius, int minLevel, int maxLevel,
            std::vector<int>& out) const;

 private:
  [[nodiscard]] int cellOf(const cv::KeyPoint& k) const noexcept;

  double cellW_{1}, cellH_{1};
  std::vector<int> start_;  // kCells + 1 offsets into index_ (empty before the first build())
  std::vector<int> index_;  // keypoint indices sorted by cell
};

struct Frame {
  double stamp{0};
  int width{0}, height{0};
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;       // N x 32, CV_8UC1
  std::vector<float> depth;  // m per keypoint, 0 = no depth
  FeatureGrid grid;
  SE3 Tcw{SE3::Identity()};

  [[nodiscard]] std::size_t size() const noexcept { return keypoints.size(); }
  // The observation of keypoint i for the residuals: (u, v, u_r) with its octave's information.
  [[nodiscard]] Observation observation(std::size_t i, const RgbdCamera& cam,
                                        const std::vector<float>& invSigma2) const;
};

// Fills `f` from a grey image and its registered depth image (CV_16UC1, value / depthFactor = m;
// depths outside [minDepth, maxDepth] are ignored). The depth of a keypoint is read at its pixel.
void buildFrame(OrbExtractor& orb, const cv::Mat& gray, const cv::Mat& depth16, double depthFactor, double stamp,
                Frame& f, double minDepth = 0.3, double maxDepth = 6.0);

}  // namespace explorb::slam
