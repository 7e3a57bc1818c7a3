#include "firmware_app/slam/frame/Frame.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::slam {

int FeatureGrid::cellOf(const cv::KeyPoint& k) const noexcept {
  const int cx = std::clamp(static_cast<int>(static_cast<double>(k.pt.x) / cellW_), 0, kCols - 1);
  const int cy = std::clamp(static_cast<int>(static_cast<double>(k.pt.y) / cellH_), 0, kRows - 1);
  return cy * kCols + cx;
}

void FeatureGrid::build(const std::vector<cv::KeyPoint>& kps, int width, int height) {
  cellW_ = static_cast<double>(width) / kCols;
  cellH_ = static_cast<double>(height) / kRows;
  // Counting sort: count per cell, running sum to each cell's end, then fill every cell from its
  // end with the keypoints in descending order, which leaves start_[c] at the cell's beginning
  // and the cell in ascending order. assign()/resize() stay within capacity once it suffices.
  start_.assign(static_cast<std::size_t>(kCells) + 1, 0);
  index_.resize(kps.size());
  for (const cv::KeyPoint& k : kps) ++start_[static_cast<std::size_t>(cellOf(k))];
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];  // start_[kCells] = N
  for (std::size_t i = kps.size(); i-- > 0;) {
    index_[static_cast<std::size_t>(--start_[static_cast<std::size_t>(cellOf(kps[i]))])] = static_cast<int>(i);
  }
}

void FeatureGrid::near(const std::vector<cv::KeyPoint>& kps, double u, double v, double radius, int minLevel,
                       int maxLevel, std::vector<int>& out) const {
  out.clear();
  if (start_.empty()) return;  // never built
  const int x0 = std::max(0, static_cast<int>(std::floor((u - radius) / cellW_)));
  const int x1 = std::min(kCols - 1, static_cast<int>(std::floor((u + radius) / cellW_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((v - radius) / cellH_)));
  const int y1 = std::min(kRows - 1, static_cast<int>(std::floor((v + radius) / cellH_)));
  if (x0 > x1 || y0 > y1) return;
  for (int y = y0; y <= y1; ++y) {
    // Cells x0..x1 of a row are adjacent in index_: one run from the first's start to the last's end.
    const int end = start_[static_cast<std::size_t>(y * kCols + x1 + 1)];
    for (int p = start_[static_cast<std::size_t>(y * kCols + x0)]; p < end; ++p) {
      const int i = index_[static_cast<std::size_t>(p)];
      const cv::KeyPoint& k = kps[static_cast<std::size_t>(i)];
      if ((minLevel >= 0 && k.octave < minLevel) || (maxLevel >= 0 && k.octave > maxLevel)) continue;
      const double du = static_cast<double>(k.pt.x) - u, dv = static_cast<double>(k.pt.y) - v;
      if (du * du + dv * dv <= radius * radius) out.push_back(i);
    }
  }
}

Observation Frame::observation(std::size_t i, const RgbdCamera& cam, const std::vector<float>& invSigma2) const {
  const cv::KeyPoint& k = keypoints[i];
  Observation o;
  o.stereo = depth[i] > 0;
  const double u = k.pt.x, v = k.pt.y;
  o.z = Vec3(u, v, o.stereo ? u - cam.bf / static_cast<double>(depth[i]) : 0.0);
  o.information = static_cast<double>(invSigma2[static_cast<std::size_t>(k.octave)]);
  return o;
}

void buildFrame(OrbExtractor& orb, const cv::Mat& gray, const cv::Mat& depth16, double depthFactor, double stamp,
                Frame& f, double minDepth, double maxDepth) {
  f.stamp = stamp;
  f.width = gray.cols;
  f.height = gray.rows;
  orb.extract(gray, f.keypoints, f.descriptors);
  f.depth.resize(f.keypoints.size());
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    const int x = std::clamp(static_cast<int>(std::lround(f.keypoints[i].pt.x)), 0, depth16.cols - 1);
    const int y = std::clamp(static_cast<int>(std::lround(f.keypoints[i].pt.y)), 0, depth16.rows - 1);
    const double d = depth16.at<std::uint16_t>(y, x) / depthFactor;
    f.depth[i] = d >= minDepth && d <= maxDepth ? static_cast<float>(d) : 0.0F;
  }
  f.grid.build(f.keypoints, f.width, f.height);
}

}  // namespace explorb::slam
