// Validation of received samples: good ones pass, each kind of malformed one is rejected with a
// reason that names the field and the expectation.
#include "drivers/dds/Validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tests/integration/dds/SampleFactory.hpp"

namespace explorb::dds {
namespace {

using test::Samples;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string reason(const Verdict& v) { return v.ok ? "<accepted>" : v.reason; }

TEST(DdsValidation, GoodSamplesOfEveryTypePass) {
  Samples s;
  EXPECT_TRUE(validate(s.color(1)).ok) << reason(validate(s.color(1)));
  EXPECT_TRUE(validate(s.cameraInfo(1)).ok);
  EXPECT_TRUE(validate(s.scan(1)).ok) << reason(validate(s.scan(1)));
  EXPECT_TRUE(validate(s.clock(1)).ok);
  EXPECT_TRUE(validate(s.groundTruth(1)).ok);
  EXPECT_TRUE(validate(s.twist(1)).ok);
  EXPECT_TRUE(validate(s.state(1)).ok);
  EXPECT_TRUE(validate(s.map(1)).ok);
  EXPECT_TRUE(validate(s.poseGraph(1)).ok);
  EXPECT_TRUE(validate(s.frontiers(1)).ok);
  EXPECT_TRUE(validate(s.timing(1)).ok);
  EXPECT_TRUE(validate(s.health(1)).ok);
  EXPECT_TRUE(validate(s.command(1)).ok);
}

TEST(DdsValidation, MalformedImagesAreRejectedWithTheReason) {
  Samples s;
  Image m = s.color(1);
  m.step = m.width * 3 - 1;
  EXPECT_EQ(reason(validate(m)), "Image: step 191 < width 64 x 3 bytes");
  m = s.color(1);
  m.width = 100000;
  EXPECT_EQ(reason(validate(m)), "Image: 100000x48 (expected 1..8192 on each side)");
  m = s.color(1);
  m.data._length -= 100;
  EXPECT_EQ(reason(validate(m)), "Image: 9116 data bytes (expected step 192 x height 48)");
  m = s.color(1);
  m.encoding = const_cast<char*>("yuv422");
  EXPECT_EQ(reason(validate(m)).rfind("Image: encoding 'yuv422' (expected rgb8", 0), 0u);
  m = s.color(1);
  m.header.stamp.nanosec = 2'000'000'000U;
  EXPECT_EQ(reason(validate(m)), "Image: header.stamp.nanosec 2000000000 (expected < 1e9)");
}

TEST(DdsValidation, InconsistentScansGridsAndPosesAreRejected) {
  Samples s;
  LaserScan scan = s.scan(1);
  scan.ranges._length = 100;
  EXPECT_EQ(reason(validate(scan)), "LaserScan: 100 ranges, but the angles give 720 beams");
  scan = s.scan(1);
  scan.range_min = 20;
  EXPECT_EQ(reason(validate(scan)), "LaserScan: range_min 20, range_max 15 (expected 0 <= min < max)");

  OccupancyGrid grid = s.map(1);
  grid.info.width = 1'000'000;
  grid.info.height = 1'000'000;
  EXPECT_EQ(reason(validate(grid)), "OccupancyGrid: 1000000x1000000 cells (expected at most 100000000)");
  grid = s.map(1);
  grid.data._length = 199;
  EXPECT_EQ(reason(validate(grid)), "OccupancyGrid: 199 cells of data (expected width 20 x height 10)");

  PoseStamped pose = s.groundTruth(1);
  pose.pose.position.y = kNaN;
  EXPECT_EQ(reason(validate(pose)), "PoseStamped.pose: position is not finite");
  pose = s.groundTruth(1);
  pose.pose.orientation.w = 2;
  EXPECT_EQ(reason(validate(pose)), "PoseStamped.pose: orientation norm^2 4.000000 (expected a unit quaternion)");

  Twist twist = s.twist(1);
  twist.angular.z = kNaN;
  EXPECT_FALSE(validate(twist).ok);
}

TEST(DdsValidation, ProjectTypesAreChecked) {
  Samples s;
  PoseGraph g = s.poseGraph(1);
  s.edges[1].weight = -1;
  EXPECT_EQ(reason(validate(g)), "PoseGraph: edge 1 weight -1 (expected finite, >= 0)");
  Command c = s.command(1);
  c.command = 9;
  EXPECT_EQ(reason(validate(c)), "Command: command 9 (expected 1 start, 2 pause, 3 resume, 4 stop, 5 return)");
  Frontiers f = s.frontiers(1);
  s.candidates[0].utility = kNaN;
  EXPECT_FALSE(validate(f).ok);
  CameraInfo ci = s.cameraInfo(1);
  ci.k[0] = 0;
  EXPECT_EQ(reason(validate(ci)), "CameraInfo: focal lengths fx 0, fy 525 (expected > 0)");
}

TEST(DdsValidation, BytesPerPixel) {
  EXPECT_EQ(bytesPerPixel("rgb8"), 3u);
  EXPECT_EQ(bytesPerPixel("16UC1"), 2u);
  EXPECT_EQ(bytesPerPixel("32FC1"), 4u);
  EXPECT_EQ(bytesPerPixel("nonsense"), 0u);
  EXPECT_EQ(bytesPerPixel(nullptr), 0u);
}

}  // namespace
}  // namespace explorb::dds
