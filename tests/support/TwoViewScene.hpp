#pragma once
// A synthetic map for the SLAM tests (SlamMappingTest, the SLAM task tests): 200 points 4-12 m
// ahead of two keyframes `baseline` apart along x, beyond the depth range (no depth, so local
// mapping has to triangulate them), each with the same random descriptor in both views; one point
// already mapped and seen by both (their covisibility).
#include <opencv2/core.hpp>

#include <random>
#include <vector>

#include "firmware_app/slam/geometry/RgbdCamera.hpp"
#include "firmware_app/slam/map/Map.hpp"

namespace explorb::test {

[[nodiscard]] inline slam::SE3 cameraAt(double x, double yawRad) {  // looking along +z, moved along x
  slam::SE3 Twc = slam::SE3::Identity();
  Twc.linear() = Eigen::AngleAxisd(yawRad, slam::Vec3::UnitY()).toRotationMatrix();
  Twc.translation() = slam::Vec3(x, 0, 0);
  return Twc.inverse();
}

struct TwoViewScene {
  slam::RgbdCamera cam;
  std::vector<slam::Vec3> truth;
  std::vector<int> truthOf0;  // the true point of each keypoint of keyframe 0
  slam::Map map;
};

[[nodiscard]] inline TwoViewScene twoViewScene(double baseline = 0.5, double noisePx = 0.3, unsigned seed = 3) {
  TwoViewScene s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-3, 3), uz(4, 12);
  std::normal_distribution<double> noise(0, noisePx);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 200; ++i) s.truth.push_back(slam::Vec3{ux(rng), ux(rng) * 0.5, uz(rng)});
  cv::Mat desc(static_cast<int>(s.truth.size()), 32, CV_8UC1);
  for (int r = 0; r < desc.rows; ++r)
    for (int c = 0; c < 32; ++c) desc.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(byte(rng));
  for (const slam::SE3& Tcw : {cameraAt(0, 0), cameraAt(baseline, 0.05)}) {
    slam::Frame f;
    f.width = 640;
    f.height = 480;
    f.Tcw = Tcw;
    std::vector<int> rows;
    for (std::size_t i = 0; i < s.truth.size(); ++i) {
      const slam::Vec3 uvr = s.cam.project(Tcw * s.truth[i]);
      const double u = uvr.x() + noise(rng), v = uvr.y() + noise(rng);
      if (u < 0 || v < 0 || u >= 640 || v >= 480) continue;
      f.keypoints.emplace_back(static_cast<float>(u), static_cast<float>(v), 31.0F, -1.0F, 0.0F, 0);
      rows.push_back(static_cast<int>(i));
    }
    f.descriptors.create(static_cast<int>(rows.size()), 32, CV_8UC1);
    for (std::size_t k = 0; k < rows.size(); ++k) desc.row(rows[k]).copyTo(f.descriptors.row(static_cast<int>(k)));
    f.depth.assign(f.size(), 0.0F);
    f.grid.build(f.keypoints, f.width, f.height);
    if (s.map.keyframes() == 0) s.truthOf0 = rows;
    (void)s.map.addKeyFrame(f, std::vector<int>(f.size(), -1));
  }
  // Covisibility comes from shared points: one anchor point seen by both makes them neighbours.
  const int anchor = s.map.addPoint(s.truth[0], 0, 0);
  s.map.addObservation(anchor, 1, 0);
  return s;
}

}  // namespace explorb::test
