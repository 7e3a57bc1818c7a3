// explorb-sim render: what the camera and the lidar see from one pose, as PNG files.
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sim_bridge/simulator/app/Commands.hpp"
#include "sim_bridge/simulator/app/ImageFiles.hpp"

namespace explorb::sim {
namespace {

// Top view of a scan, 2 cm per pixel, the robot in red at the centre.
cv::Mat drawScan(const std::vector<float>& ranges, const BasePose& pose, double maxRange) {
  constexpr double kMetresPerPixel = 0.02;
  const int side = std::min(static_cast<int>(2 * maxRange / kMetresPerPixel) + 1, 1501);
  cv::Mat img(side, side, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Point centre(img.cols / 2, img.rows / 2);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (!std::isfinite(ranges[i])) continue;
    const double a = pose.yaw - M_PI + 2 * M_PI * static_cast<double>(i) / static_cast<double>(ranges.size());
    const double r = ranges[i];
    const cv::Point p(centre.x + static_cast<int>(r * std::cos(a) / kMetresPerPixel),
                      centre.y - static_cast<int>(r * std::sin(a) / kMetresPerPixel));
    cv::circle(img, p, 1, cv::Scalar(0, 0, 0), cv::FILLED);
  }
  cv::circle(img, centre, static_cast<int>(0.15 / kMetresPerPixel), cv::Scalar(0, 0, 255), 1);
  cv::line(img, centre,
           centre + cv::Point(static_cast<int>(10 * std::cos(pose.yaw)), -static_cast<int>(10 * std::sin(pose.yaw))),
           cv::Scalar(0, 0, 255), 1);
  return img;
}

}  // namespace

int renderCommand(const SimOptions& options, const LoadedWorld& world) {
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(world.world, *world.scene, *world.collider, options.sim);
  const RgbdImage& img = sim.renderCamera();
  const std::vector<float>& ranges = sim.castLidar();
  const auto t1 = std::chrono::steady_clock::now();

  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  cv::Mat bgr;
  cv::cvtColor(img.color, bgr, cv::COLOR_RGB2BGR);
  const std::filesystem::path dir(options.out);
  const BasePose& pose = options.sim.start;
  if (ec || !writePngAtomically(dir / "color.png", bgr) || !writePngAtomically(dir / "depth.png", img.depth) ||
      !writePngAtomically(dir / "scan.png", drawScan(ranges, pose, options.sim.lidar.maxRange))) {
    std::fprintf(stderr, "explorb-sim: cannot write the images into %s\n", options.out.c_str());
    return 1;
  }
  std::printf(
      "rendered at (%.2f, %.2f, %.2f rad): %s/{color,depth,scan}.png; load + BVH %.0f ms, RGB-D + scan %.1f ms\n",
      pose.x, pose.y, pose.yaw, options.out.c_str(), world.loadMillis,
      std::chrono::duration<double, std::milli>(t1 - t0).count());
  return 0;
}

}  // namespace explorb::sim
