// Tests of mapping/DepthScan on synthetic Kinect depth images (640x480, the simulator's intrinsics and
// mount): a wall ahead is seen at its range across the field of view; the floor, what is above the
// base and pixels without depth are no obstacle; a sill between them is seen where it is and only
// there; no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "firmware_app/mapping/DepthScan.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::mapping {
namespace {

constexpr int kWidth = 640, kHeight = 480;
const DepthCamera kCamera{};  // 525 px, (319.5, 239.5), 0.20 m ahead of and 0.21 m above the base centre

struct Image {
  std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(static_cast<std::size_t>(kWidth) * kHeight, 0);
  std::uint16_t& at(int u, int v) { return depth[static_cast<std::size_t>(v) * kWidth + static_cast<std::size_t>(u)]; }
  // Rows below the horizon see the floor (where their depth is inside the Kinect's 0.5..4.5 m).
  void floor() {
    for (int v = 0; v < kHeight; ++v) {
      const double down = (v - kCamera.cy) / kCamera.fy;
      const double z = down > 0 ? kCamera.height / down : 0.0;
      for (int u = 0; u < kWidth; ++u)
        at(u, v) = z >= 0.5 && z <= 4.5 ? static_cast<std::uint16_t>(std::lround(1000 * z)) : 0;
    }
  }
  // A vertical face across columns [u0, u1) at optical depth z, between heights low and high above the floor.
  void face(int u0, int u1, double z, double low, double high) {
    for (int v = 0; v < kHeight; ++v) {
      const double h = kCamera.height - (v - kCamera.cy) / kCamera.fy * z;
      if (h < low || h > high) continue;
      for (int u = u0; u < u1; ++u) at(u, v) = static_cast<std::uint16_t>(std::lround(1000 * z));
    }
  }
  int scan(DepthScan& out) const { return depthScan(depth.data(), kWidth, kHeight, kCamera, DepthScanOptions{}, out); }
};

double beamAngle(int i) { return DepthScan::kAngleMin + i * DepthScan::kAngleIncrement; }

TEST(DepthScan, AWallAheadIsSeenAtItsRangeAcrossTheFieldOfView) {
  Image img;
  img.face(0, kWidth, 1.5, -1.0, 2.0);  // the whole image: a wall 1.5 m ahead of the camera
  DepthScan out;
  const test::AllocationScope scope;
  const int seen = img.scan(out);
  EXPECT_EQ(scope.count(), 0u);
  // The camera sees +-31.3 degrees; on a wall 1.5 m ahead, from the base centre 0.2 m behind it,
  // that is +-28.1 degrees (0.49 rad), a beam every 0.01 rad.
  EXPECT_NEAR(seen, 2 * 0.49 / DepthScan::kAngleIncrement + 1, 2);
  for (int i = 0; i < DepthScan::kBeams; ++i) {
    const double a = beamAngle(i);
    if (std::abs(a) < 0.49) {
      // The plane x = 1.7 m in base_link, to within the beam's width.
      EXPECT_NEAR(out.ranges[static_cast<std::size_t>(i)], 1.7 / std::cos(a), 0.012) << i;
    } else if (std::abs(a) > 0.52) {
      EXPECT_EQ(out.ranges[static_cast<std::size_t>(i)], 0.0F) << "outside the field of view: " << i;
    }
  }
}

TEST(DepthScan, TheFloorWhatIsAboveTheBaseAndPixelsWithoutDepthAreNoObstacle) {
  Image img;
  DepthScan out;
  EXPECT_EQ(img.scan(out), 0) << "no depth at all";
  img.floor();
  EXPECT_EQ(img.scan(out), 0) << "the floor";
  img.face(0, kWidth, 1.0, 0.6, 1.0);  // a shelf board above the base
  EXPECT_EQ(img.scan(out), 0) << "above maxHeight";
  img.face(0, kWidth, 4.0, -1.0, 2.0);  // a wall beyond rangeMax
  EXPECT_EQ(img.scan(out), 0) << "beyond rangeMax";
}

TEST(DepthScan, ASillAboveTheLidarIsSeenWhereItIsAndOnlyThere) {
  Image img;
  img.floor();
  img.face(300, 340, 1.0, 0.30, 0.40);  // 40 columns about the centre, 1 m ahead: +-1.9 degrees from the camera
  DepthScan out;
  const int seen = img.scan(out);
  EXPECT_GE(seen, 4);
  EXPECT_LE(seen, 8);
  for (int i = 0; i < DepthScan::kBeams; ++i) {
    const float r = out.ranges[static_cast<std::size_t>(i)];
    if (r == 0.0F) continue;
    EXPECT_LT(std::abs(beamAngle(i)), 0.035) << i;  // atan(0.035 / 1.2), and half a beam
    EXPECT_NEAR(r, 1.2, 0.01) << i;
  }
}

}  // namespace
}  // namespace explorb::mapping
