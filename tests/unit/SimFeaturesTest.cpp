// Rendered views are good SLAM input: a house view has at least 500 ORB features (ORB-SLAM2's
// settings: 1000 features, scale 1.2, 8 levels, FAST 20) spread over the image, no blank quadrant.
// Also the built-in procedural world. Needs the AWS worlds for the house (skipped, naming the path,
// without them).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_bridge/render/Sensors.hpp"
#include "sim_bridge/world/ProceduralWorld.hpp"
#include "sim_bridge/world/WorldLoader.hpp"

namespace explorb::sim {
namespace {

std::string worldsDir() {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  return (env != nullptr && *env != '\0' ? std::string(env) : std::string(EXPLORB_SOURCE_DIR) + "/../shared/data") + "/worlds";
}

// Keypoints per image quadrant of a rendered view.
std::array<int, 4> orbQuadrants(const World& w, const BasePose& pose, int& total) {
  const RayScene scene = std::move(std::get<RayScene>(RayScene::build(w)));
  std::mt19937_64 rng(7);
  RgbdImage img;
  renderRgbd(scene, w, CameraModel::kinect(), pose, rng, img);
  cv::Mat gray;
  cv::cvtColor(img.color, gray, cv::COLOR_RGB2GRAY);
  std::vector<cv::KeyPoint> kps;
  cv::ORB::create(1000, 1.2F, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20)->detect(gray, kps);
  std::array<int, 4> q{};
  for (const auto& k : kps) q[(k.pt.x >= 320 ? 1 : 0) + (k.pt.y >= 240 ? 2 : 0)]++;
  total = static_cast<int>(kps.size());
  return q;
}

TEST(SimFeatures, HouseViewHasOrbFeaturesInEveryQuadrant) {
  if (!std::filesystem::exists(worldsDir() + "/small-house")) GTEST_SKIP() << "no AWS worlds under " << worldsDir();
  WorldLoadOptions o;
  o.dataDir = worldsDir();
  auto loaded = loadWorld("house", o);
  ASSERT_TRUE(std::holds_alternative<World>(loaded)) << std::get<std::string>(loaded);
  for (const BasePose pose : {BasePose{0, 0, 0}, BasePose{2, 1, 1.57}}) {
    int total = 0;
    const auto q = orbQuadrants(std::get<World>(loaded), pose, total);
    EXPECT_GE(total, 500) << "pose " << pose.x << "," << pose.y;
    for (int i = 0; i < 4; ++i) EXPECT_GE(q[static_cast<std::size_t>(i)], 20) << "quadrant " << i << " at pose " << pose.x << "," << pose.y;
  }
}

TEST(SimFeatures, ProceduralViewHasOrbFeatures) {
  int total = 0;
  const auto q = orbQuadrants(proceduralWorld(1), {0, 0, 0}, total);
  EXPECT_GE(total, 500);
  // The procedural floor's plank texture is the weakest part of the view (19 keypoints in a bottom
  // quadrant when written): a richer floor texture is an open improvement.
  for (int n : q) EXPECT_GE(n, 10);
}

}  // namespace
}  // namespace explorb::sim
