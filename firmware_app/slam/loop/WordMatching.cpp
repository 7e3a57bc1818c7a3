#include "firmware_app/slam/loop/WordMatching.hpp"

#include <opencv2/core/hal/hal.hpp>

namespace explorb::slam {

int matchByWords(const FeatureVector& wordsA, const cv::Mat& descriptorsA, const std::vector<int>& pointsA,
                 const FeatureVector& wordsB, const cv::Mat& descriptorsB, std::vector<int>& pointOfB,
                 const WordMatchOptions& o) {
  thread_local std::vector<int> distance;
  pointOfB.assign(static_cast<std::size_t>(descriptorsB.rows), -1);
  distance.assign(static_cast<std::size_t>(descriptorsB.rows), 256);
  const auto& a = wordsA.entries;
  const auto& b = wordsB.entries;
  int matches = 0;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].first < b[j].first) {
      ++i;
    } else if (b[j].first < a[i].first) {
      ++j;
    } else {
      const std::uint32_t node = a[i].first;
      const std::size_t bBegin = j;
      while (j < b.size() && b[j].first == node) ++j;
      for (; i < a.size() && a[i].first == node; ++i) {
        const int kpA = a[i].second;
        if (pointsA[static_cast<std::size_t>(kpA)] < 0) continue;
        const uchar* da = descriptorsA.ptr<uchar>(kpA);
        int best = 256, second = 256, bestKp = -1;
        for (std::size_t k = bBegin; k < j; ++k) {
          const int d = cv::hal::normHamming(da, descriptorsB.ptr<uchar>(b[k].second), descriptorsB.cols);
          if (d < best) {
            second = best;
            best = d;
            bestKp = b[k].second;
          } else if (d < second) {
            second = d;
          }
        }
        if (bestKp < 0 || best > o.maxDistance || best >= o.ratio * second) continue;
        const auto kb = static_cast<std::size_t>(bestKp);
        if (best >= distance[kb]) continue;
        if (pointOfB[kb] < 0) ++matches;
        pointOfB[kb] = pointsA[static_cast<std::size_t>(kpA)];
        distance[kb] = best;
      }
    }
  }
  return matches;
}

DepthRansac ransacOnDepth(const Frame& f, const std::vector<int>& pointOfKp,
                          const std::function<const Vec3*(int)>& positionOf, const RgbdCamera& cam,
                          const RigidRansacOptions& o) {
  DepthRansac out;
  std::vector<Vec3> a, b;
  std::vector<double> tolerance;
  for (std::size_t j = 0; j < pointOfKp.size(); ++j) {
    if (pointOfKp[j] < 0 || f.depth[j] <= 0) continue;
    const Vec3* Xw = positionOf(pointOfKp[j]);
    if (Xw == nullptr) continue;
    const double z = f.depth[j];
    a.push_back(*Xw);
    b.push_back(cam.unproject(f.keypoints[j].pt.x, f.keypoints[j].pt.y, z));
    tolerance.push_back(RgbdCamera::depthPointTolerance(z));
    out.keypoints.push_back(static_cast<int>(j));
  }
  out.ransac = ransacRigid(a, b, tolerance, o);
  return out;
}

}  // namespace explorb::slam
