// Ray-cast sensors in a box room of known geometry: noiseless depth and lidar within 1 mm of the
// exact distances, and camera and lidar agree where they see the same wall.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_bridge/simulator/render/Sensors.hpp"

namespace explorb::sim {
namespace {

// An axis-aligned box (two triangles a face) as one mesh.
Mesh box(float x0, float y0, float z0, float x1, float y1, float z1, int material) {
  Mesh m;
  m.source = "box";
  m.material = material;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? x1 : x0, i & 2 ? y1 : y0, i & 4 ? z1 : z0});
  m.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  return m;
}

// A 6 x 4 m room (inside x in [-3, 3], y in [-2, 2]), walls 0.1 m thick and 2.5 m high, a floor.
World boxRoom() {
  World w;
  w.name = "box-room";
  w.materials = {Material{{0.8F, 0.2F, 0.2F}, -1}, Material{{0.5F, 0.5F, 0.5F}, -1}};
  w.visual.push_back(box(3.0F, -2.1F, 0, 3.1F, 2.1F, 2.5F, 0));    // +x wall
  w.visual.push_back(box(-3.1F, -2.1F, 0, -3.0F, 2.1F, 2.5F, 0));  // -x wall
  w.visual.push_back(box(-3.1F, 2.0F, 0, 3.1F, 2.1F, 2.5F, 0));    // +y wall
  w.visual.push_back(box(-3.1F, -2.1F, 0, 3.1F, -2.0F, 2.5F, 0));  // -y wall
  w.visual.push_back(box(-3.1F, -2.1F, -0.1F, 3.1F, 2.1F, 0, 1));  // floor
  w.ceilingHeight = 2.5F;
  w.minX = -3.1F;
  w.maxX = 3.1F;
  w.minY = -2.1F;
  w.maxY = 2.1F;
  return w;
}

CameraModel exactCamera() {
  CameraModel c = CameraModel::kinect();
  c.noiseA = c.noiseB = 0;
  return c;
}

TEST(SimRender, NoiselessDepthIsExactToAMillimetre) {
  const World w = boxRoom();
  auto built = RayScene::build(w);
  ASSERT_TRUE(std::holds_alternative<RayScene>(built)) << std::get<std::string>(built);
  const RayScene& scene = std::get<RayScene>(built);
  const CameraModel cam = exactCamera();
  std::mt19937_64 rng(1);
  RgbdImage img;
  const BasePose pose{0.5, 0.3, 0.0};
  renderRgbd(scene, w, cam, pose, rng, img);
  ASSERT_EQ(img.depth.cols, 640);
  // Facing +x: every pixel on the far wall has optical depth 3.0 - (0.5 + 0.20) = 2.3 m, whatever its row/column.
  int checked = 0;
  for (int y = 120; y < 280; y += 10) {  // below row ~285 the floor comes first (0.21 m camera height)
    for (int x = 100; x < 540; x += 20) {
      EXPECT_NEAR(img.depth.at<std::uint16_t>(y, x), 2300, 1) << "pixel " << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  // Looking down at the floor: depth from the 0.21 m camera height (the bottom rows see the floor
  // closer than the 0.5 m minimum and are invalid).
  EXPECT_EQ(img.depth.at<std::uint16_t>(479, 320), 0);
  const int row = 400;
  const double b = (row - cam.cy) / cam.fy;  // ray slope below the axis
  EXPECT_NEAR(img.depth.at<std::uint16_t>(row, 320), std::lround(1000 * 0.21 / b), 1);
  // Shading: the red wall is red.
  const cv::Vec3b c = img.color.at<cv::Vec3b>(240, 320);
  EXPECT_GT(c[0], 2 * c[1]);
}

TEST(SimRender, DepthRangeLimitsAndNoiseModel) {
  const World w = boxRoom();
  const RayScene scene = std::move(std::get<RayScene>(RayScene::build(w)));
  CameraModel cam = exactCamera();
  cam.maxDepth = 2.0;  // the wall at 2.3 m is out of range
  std::mt19937_64 rng(2);
  RgbdImage img;
  renderRgbd(scene, w, cam, {0.5, 0.3, 0.0}, rng, img);
  EXPECT_EQ(img.depth.at<std::uint16_t>(240, 320), 0) << "beyond maxDepth is invalid, not clipped";
  cam = CameraModel::kinect();  // with noise: sigma(2.3 m) = 0.0012 + 0.0019 * 1.9^2 = 8.1 mm
  renderRgbd(scene, w, cam, {0.5, 0.3, 0.0}, rng, img);
  double sum = 0, sq = 0;
  int n = 0;
  for (int y = 200; y < 280; ++y) {
    for (int x = 280; x < 360; ++x) {
      const double e = img.depth.at<std::uint16_t>(y, x) - 2300.0;
      sum += e;
      sq += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.5);
  EXPECT_NEAR(std::sqrt(sq / n), 8.1, 0.8);
}

TEST(SimRender, LidarIsExactAndAgreesWithTheCamera) {
  const World w = boxRoom();
  const RayScene scene = std::move(std::get<RayScene>(RayScene::build(w)));
  LidarModel lidar;
  lidar.sigma = 0;
  std::mt19937_64 rng(3);
  std::vector<float> ranges;
  const BasePose pose{0.5, 0.3, 0.4};
  castScan(scene, lidar, pose, rng, ranges);
  ASSERT_EQ(ranges.size(), 720u);
  for (int i = 0; i < 720; i += 7) {
    const double a = pose.yaw - M_PI + 2 * M_PI * i / 720;
    const double dx = std::cos(a), dy = std::sin(a);
    const double tx = dx > 0 ? (3.0 - pose.x) / dx : (-3.0 - pose.x) / dx;
    const double ty = dy > 0 ? (2.0 - pose.y) / dy : (-2.0 - pose.y) / dy;
    EXPECT_NEAR(ranges[static_cast<std::size_t>(i)], std::min(tx, ty), 0.001) << "beam " << i;
  }
  // The beam straight ahead (index 360) and the camera's centre pixel see the same wall point
  // (the camera sits 0.20 m ahead of the lidar on the same line).
  RgbdImage img;
  renderRgbd(scene, w, exactCamera(), pose, rng, img);
  EXPECT_NEAR(img.depth.at<std::uint16_t>(240, 320) / 1000.0 + 0.20, ranges[360], 0.0015);
}

TEST(SimRender, EmptyDirectionsGiveInfiniteRanges) {
  World w = boxRoom();
  w.visual.erase(w.visual.begin());  // open the +x side
  const RayScene scene = std::move(std::get<RayScene>(RayScene::build(w)));
  LidarModel lidar;
  std::mt19937_64 rng(4);
  std::vector<float> ranges;
  castScan(scene, lidar, {0, 0, 0}, rng, ranges);
  EXPECT_TRUE(std::isinf(ranges[360])) << "nothing within 15 m straight ahead";
}

}  // namespace
}  // namespace explorb::sim
