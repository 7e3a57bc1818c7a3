// explorb-sim: the simulator bridge. This stage: `render`, what the camera and lidar see from a
// pose. Running a world live over DDS (`run`) and scripted drives (`drive`) come next (issue 4).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sim_bridge/render/Sensors.hpp"
#include "sim_bridge/world/ProceduralWorld.hpp"
#include "sim_bridge/world/WorldLoader.hpp"

namespace {

using namespace explorb::sim;

const char* kUsage =
    "usage: explorb-sim render [--world house|bookstore|procedural|FILE.world] [--data DIR] [--seed N]\n"
    "                          [--pose X Y YAW] [--camera kinect|paper720] [--noise on|off] --out DIR\n"
    "Writes DIR/color.png, DIR/depth.png (16-bit, mm) and DIR/scan.png (lidar, top view, 2 cm/px) as the\n"
    "robot's sensors see them at pose X Y (m) YAW (rad). --world defaults to the house when the AWS worlds\n"
    "are found, else the built-in procedural world. --data (the folder holding worlds/) defaults to\n"
    "$EXPLORB_DATA_DIR, else the source tree's ../shared/data.\n"
    "Exit codes: 0 ok, 1 the world or the output failed, 2 bad command line.\n";

int usage(const std::string& why) {
  std::fprintf(stderr, "explorb-sim: %s\n%s", why.c_str(), kUsage);
  return 2;
}

bool toDouble(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0' && std::isfinite(v);
}

bool writePng(const std::filesystem::path& path, const cv::Mat& img) {
  const std::string part = path.string() + ".part.png";
  if (!cv::imwrite(part, img)) return false;
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  return !ec;
}

cv::Mat drawScan(const std::vector<float>& ranges, const BasePose& pose, double maxRange) {
  constexpr double kMetresPerPixel = 0.02;
  const int side = static_cast<int>(2 * maxRange / kMetresPerPixel) + 1;
  cv::Mat img(std::min(side, 1501), std::min(side, 1501), CV_8UC3, cv::Scalar(255, 255, 255));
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
  cv::line(img, centre, centre + cv::Point(static_cast<int>(10 * std::cos(pose.yaw)), -static_cast<int>(10 * std::sin(pose.yaw))),
           cv::Scalar(0, 0, 255), 1);
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.empty() || a[0] == "--help" || a[0] == "-h") {
    std::printf("%s", kUsage);
    return a.empty() ? 2 : 0;
  }
  if (a[0] != "render") return usage("unknown command '" + a[0] + "' (this build has: render)");
  std::string worldName, out, cameraName = "kinect";
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  std::string dataDir = env != nullptr ? env : EXPLORB_DEFAULT_DATA_DIR;
  BasePose pose;
  double seed = 1;
  bool noise = true;
  for (std::size_t i = 1; i < a.size(); ++i) {
    auto next = [&](std::string& v) {
      if (i + 1 >= a.size()) return false;
      v = a[++i];
      return true;
    };
    std::string v;
    if (a[i] == "--world" && next(v)) worldName = v;
    else if (a[i] == "--data" && next(v)) dataDir = v;
    else if (a[i] == "--out" && next(v)) out = v;
    else if (a[i] == "--camera" && next(v)) cameraName = v;
    else if (a[i] == "--noise" && next(v) && (v == "on" || v == "off")) noise = v == "on";
    else if (a[i] == "--seed" && next(v) && toDouble(v, seed) && seed >= 0) {
    } else if (a[i] == "--pose" && i + 3 < a.size()) {
      if (!toDouble(a[i + 1], pose.x) || !toDouble(a[i + 2], pose.y) || !toDouble(a[i + 3], pose.yaw)) {
        return usage("--pose expects three numbers X Y YAW");
      }
      i += 3;
    } else {
      return usage("bad or incomplete argument '" + a[i] + "'");
    }
  }
  if (out.empty()) return usage("--out DIR is required");
  CameraModel cam;
  if (cameraName == "kinect") cam = CameraModel::kinect();
  else if (cameraName == "paper720") cam = CameraModel::paper720();
  else return usage("--camera must be kinect or paper720, got '" + cameraName + "'");
  LidarModel lidar;
  if (!noise) {
    cam.noiseA = cam.noiseB = 0;
    lidar.sigma = 0;
  }

  const auto t0 = std::chrono::steady_clock::now();
  World world;
  const std::string worldsDir = dataDir + "/worlds";
  const bool awsFound = std::filesystem::exists(std::filesystem::path(worldsDir) / "small-house/worlds/small_house.world");
  if (worldName.empty()) worldName = awsFound ? "house" : "procedural";
  if (worldName == "procedural") {
    world = proceduralWorld(static_cast<std::uint32_t>(seed));
  } else {
    WorldLoadOptions options;
    options.dataDir = worldsDir;
    auto loaded = loadWorld(worldName, options);
    if (auto* e = std::get_if<std::string>(&loaded)) {
      std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
      if (!awsFound) std::fprintf(stderr, "  (no AWS worlds under %s: set --data or EXPLORB_DATA_DIR to the folder holding worlds/, or use --world procedural)\n", worldsDir.c_str());
      return 1;
    }
    world = std::move(std::get<World>(loaded));
  }
  std::printf("%s\n", world.summary().c_str());
  for (const std::string& s : world.substitutions) std::printf("  substituted: %s\n", s.c_str());
  auto built = RayScene::build(world);
  if (auto* e = std::get_if<std::string>(&built)) {
    std::fprintf(stderr, "explorb-sim: %s\n", e->c_str());
    return 1;
  }
  const RayScene& scene = std::get<RayScene>(built);
  const auto t1 = std::chrono::steady_clock::now();

  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  RgbdImage img;
  renderRgbd(scene, world, cam, pose, rng, img);
  std::vector<float> ranges;
  castScan(scene, lidar, pose, rng, ranges);
  const auto t2 = std::chrono::steady_clock::now();

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  cv::Mat bgr;
  cv::cvtColor(img.color, bgr, cv::COLOR_RGB2BGR);
  const std::filesystem::path dir(out);
  if (ec || !writePng(dir / "color.png", bgr) || !writePng(dir / "depth.png", img.depth) ||
      !writePng(dir / "scan.png", drawScan(ranges, pose, lidar.maxRange))) {
    std::fprintf(stderr, "explorb-sim: cannot write the images into %s\n", out.c_str());
    return 1;
  }
  std::printf("rendered at (%.2f, %.2f, %.2f rad): %s/{color,depth,scan}.png; load + BVH %.0f ms, RGB-D + scan %.1f ms\n",
              pose.x, pose.y, pose.yaw, out.c_str(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
  return 0;
}
