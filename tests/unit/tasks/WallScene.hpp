#pragma once
// The camera's view for the SLAM task tests, rendered by hand: a flat textured wall kWallZ ahead of
// the first camera (its optical frame: x right, y down, z ahead), seen by a camera moved along x
// and not turned, so every frame's true pose is known. Colour rgb8 and depth in millimetres, as
// the simulator sends them (CameraFeed.hpp).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <vector>

#include "firmware_app/slam/geometry/RgbdCamera.hpp"

namespace explorb::app::tasktest {

constexpr int kW = 640, kH = 480;
constexpr double kWallZ = 2.0;     // m ahead of the first camera
constexpr double kTexel = 0.0025;  // m per texel of the wall's texture
constexpr int kTexture = 2000;     // texels a side: a 5 m x 5 m wall centred on the first camera's axis

// Blobs and boxes of random grey on a mid-grey wall, slightly blurred: corners at every scale.
inline cv::Mat wallTexture() {
  cv::Mat t(kTexture, kTexture, CV_8UC1, cv::Scalar(128));
  cv::RNG rng(21);
  for (int i = 0; i < 6000; ++i) {
    const cv::Point c(rng.uniform(0, kTexture), rng.uniform(0, kTexture));
    const int r = rng.uniform(4, 30);
    const cv::Scalar grey(rng.uniform(0, 256));
    if (i % 2 == 0) {
      cv::circle(t, c, r, grey, cv::FILLED);
    } else {
      cv::rectangle(t, c, c + cv::Point(r, rng.uniform(4, 30)), grey, cv::FILLED);
    }
  }
  cv::GaussianBlur(t, t, cv::Size(3, 3), 0);
  return t;
}

// The wall seen by the camera at x = `tx` (optical frame, looking along +z), as rgb8 and depth (mm).
struct View {
  cv::Mat rgb = cv::Mat(kH, kW, CV_8UC3);  // not {...}: that would be cv::Mat's initializer-list constructor
  std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kW * kH, static_cast<std::uint16_t>(kWallZ * 1000));
};
inline void render(const cv::Mat& texture, const slam::RgbdCamera& cam, double tx, View& out) {
  cv::Mat mapX(kH, kW, CV_32FC1), mapY(kH, kW, CV_32FC1), gray;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const double X = (u - cam.cx) / cam.fx * kWallZ + tx, Y = (v - cam.cy) / cam.fy * kWallZ;
      mapX.at<float>(v, u) = static_cast<float>(X / kTexel + kTexture / 2.0);
      mapY.at<float>(v, u) = static_cast<float>(Y / kTexel + kTexture / 2.0);
    }
  }
  cv::remap(texture, gray, mapX, mapY, cv::INTER_LINEAR);
  cv::cvtColor(gray, out.rgb, cv::COLOR_GRAY2RGB);
}

}  // namespace explorb::app::tasktest
