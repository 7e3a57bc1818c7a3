// Rendered views are good SLAM input: a house view has at least 500 ORB features (ORB-SLAM2's
// settings: 1000 features, scale 1.2, 8 levels, FAST 20) spread over the image, no blank quadrant.
// The features are stable frame to frame: after one frame's motion at the paper's limits
// (0.2 m/s and 0.5 rad/s at 30 Hz: 7 mm and 1 degree) most are found again with the same
// descriptor. Also the built-in procedural world. Needs the AWS worlds for the house (skipped, naming the path,
// without them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_bridge/simulator/render/Sensors.hpp"
#include "sim_bridge/simulator/world/ProceduralWorld.hpp"
#include "sim_bridge/simulator/world/WorldLoader.hpp"

namespace explorb::sim {
namespace {

std::string worldsDir() {
  const char* env = std::getenv("EXPLORB_DATA_DIR");
  return (env != nullptr && *env != '\0' ? std::string(env) : std::string(EXPLORB_SOURCE_DIR) + "/../shared/data") +
         "/worlds";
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

// The house, loaded once for the tests that need it; empty when the AWS worlds are missing.
const World* house() {
  static const std::optional<World> w = []() -> std::optional<World> {
    if (!std::filesystem::exists(worldsDir() + "/small-house")) return std::nullopt;
    WorldLoadOptions o;
    o.dataDir = worldsDir();
    auto loaded = loadWorld("house", o);
    if (!std::holds_alternative<World>(loaded)) return std::nullopt;
    return std::move(std::get<World>(loaded));
  }();
  return w ? &*w : nullptr;
}

TEST(SimFeatures, HouseViewHasOrbFeaturesInEveryQuadrant) {
  if (house() == nullptr) GTEST_SKIP() << "no AWS worlds under " << worldsDir();
  for (const BasePose pose : {BasePose{0, 0, 0}, BasePose{2, 1, 1.57}}) {
    int total = 0;
    const auto q = orbQuadrants(*house(), pose, total);
    EXPECT_GE(total, 500) << "pose " << pose.x << "," << pose.y;
    for (int i = 0; i < 4; ++i)
      EXPECT_GE(q[static_cast<std::size_t>(i)], 20) << "quadrant " << i << " at pose " << pose.x << "," << pose.y;
  }
}

// Fraction of the ORB features of the view at `a` matched (mutual nearest, Hamming < 40, moved
// less than 20 px) in the view at `b`, each rendered with its own noise.
double repeatability(const World& w, const BasePose& a, const BasePose& b) {
  const RayScene scene = std::move(std::get<RayScene>(RayScene::build(w)));
  auto orb = cv::ORB::create(1000, 1.2F, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
  std::vector<cv::KeyPoint> kp[2];
  cv::Mat desc[2];
  const BasePose poses[2] = {a, b};
  for (int i = 0; i < 2; ++i) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(11 + i));
    RgbdImage img;
    renderRgbd(scene, w, CameraModel::kinect(), poses[i], rng, img);
    cv::Mat gray;
    cv::cvtColor(img.color, gray, cv::COLOR_RGB2GRAY);
    orb->detectAndCompute(gray, cv::noArray(), kp[i], desc[i]);
  }
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(desc[0], desc[1], matches);
  int good = 0;
  for (const cv::DMatch& m : matches) {
    const cv::Point2f d =
        kp[0][static_cast<std::size_t>(m.queryIdx)].pt - kp[1][static_cast<std::size_t>(m.trainIdx)].pt;
    good += m.distance < 40 && std::hypot(d.x, d.y) < 20 ? 1 : 0;
  }
  return kp[0].empty() ? 0.0 : static_cast<double>(good) / static_cast<double>(kp[0].size());
}

TEST(SimFeatures, HouseFeaturesAreStableFromFrameToFrame) {
  if (house() == nullptr) GTEST_SKIP() << "no AWS worlds under " << worldsDir();
  for (const auto& [a, b] : {std::pair{BasePose{2, 1, 1.57}, BasePose{2, 1.007, 1.587}},
                             std::pair{BasePose{0, 0, 0}, BasePose{0.007, 0, 0.017}}}) {
    const double r = repeatability(*house(), a, b);
    std::printf("house at (%.0f, %.0f): %.0f %% of the ORB features found again one frame later\n", a.x, a.y, 100 * r);
    EXPECT_GE(r, 0.45) << "52 % and 57 % when written";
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
