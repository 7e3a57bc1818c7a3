// The simulation core and what explorb-sim's commands build on it: event times exact in sim time,
// determinism for a seed, commands moving the base, the DDS messages' fields, the command line's
// errors, and the TUM recorder's complete-or-absent folders.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim_bridge/simulator/app/CommandLine.hpp"
#include "sim_bridge/simulator/app/SensorMessages.hpp"
#include "sim_bridge/simulator/app/Simulation.hpp"
#include "sim_bridge/simulator/app/TumRecorder.hpp"
#include "tests/unit/SimTestWorld.hpp"

namespace explorb::sim {
namespace {

struct Fixture {
  World world = test::room();
  RayScene scene = std::move(std::get<RayScene>(RayScene::build(world)));
  Collider collider{world};
};

TEST(SimSimulation, EventsFallExactlyOnTheirRates) {
  Fixture f;
  Simulation sim(f.world, f.scene, f.collider, SimSettings{});
  std::vector<rt::Nanos> camera, scan;
  int clocks = 0;
  while (sim.now() < rt::kNanosPerSecond) {
    const Due d = sim.advance();
    if (sim.now() >= rt::kNanosPerSecond) break;
    clocks += d.clock;
    if (d.camera) camera.push_back(sim.now());
    if (d.scan) scan.push_back(sim.now());
  }
  EXPECT_EQ(clocks, 100);
  ASSERT_EQ(camera.size(), 30u);
  ASSERT_EQ(scan.size(), 10u);
  EXPECT_EQ(camera[1], 33'333'333);
  EXPECT_EQ(camera[2], 66'666'667);
  EXPECT_EQ(camera[29], 966'666'667);
  EXPECT_EQ(scan[3], 300'000'000);
}

TEST(SimSimulation, SameSeedSameImagesOtherSeedOtherNoise) {
  Fixture f;
  SimSettings s;
  s.start = {0.5, 0.2, 0.3};
  Simulation a(f.world, f.scene, f.collider, s), b(f.world, f.scene, f.collider, s);
  s.seed = 2;
  Simulation c(f.world, f.scene, f.collider, s);
  const cv::Mat da = a.renderCamera().depth.clone();
  EXPECT_EQ(cv::norm(da, b.renderCamera().depth, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(da, c.renderCamera().depth, cv::NORM_L1), 0.0) << "the noise follows the seed";
  EXPECT_EQ(a.castLidar(), b.castLidar());
}

TEST(SimSimulation, CommandsMoveTheBaseInSimTime) {
  Fixture f;
  Simulation sim(f.world, f.scene, f.collider, SimSettings{});
  sim.command(0.2, 0.0);
  while (sim.now() < 3 * rt::kNanosPerSecond) (void)sim.advance();
  // 0.7 m/s^2 up to 0.2 m/s: 0.2^2 / (2 * 0.7) = 0.0286 m while accelerating, then 0.2 m/s.
  EXPECT_NEAR(sim.drive().pose.x, 0.2 * 3 - 0.2 * 0.2 / (2 * 0.7), 1e-3);
  sim.command(0, 0);
  while (sim.now() < 4 * rt::kNanosPerSecond) (void)sim.advance();
  EXPECT_EQ(sim.drive().v, 0.0);
}

TEST(SimMessages, ImagesCameraInfoScanAndPose) {
  cv::Mat rgb(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)), depth(4, 6, CV_16UC1, cv::Scalar(1234));
  const dds::Image c = imageMessage(rgb, 1'500'000'000);
  EXPECT_STREQ(c.encoding, "rgb8");
  EXPECT_EQ(c.step, 18u);
  EXPECT_EQ(c.data._length, 72u);
  EXPECT_EQ(c.header.stamp.sec, 1);
  EXPECT_EQ(c.header.stamp.nanosec, 500'000'000u);
  EXPECT_STREQ(c.header.frame_id, "camera_link");
  const dds::Image d = imageMessage(depth, 0);
  EXPECT_STREQ(d.encoding, "16UC1");
  EXPECT_EQ(d.step, 12u);
  EXPECT_EQ(d.is_bigendian, 0);
  std::uint16_t v = 0;
  std::memcpy(&v, d.data._buffer, 2);
  EXPECT_EQ(v, 1234);

  std::array<double, 5> dist{};
  const dds::CameraInfo info = cameraInfoMessage(CameraModel::paper720(), 0, dist);
  EXPECT_EQ(info.width, 720u);
  EXPECT_EQ(info.k[0], 360.0);
  EXPECT_EQ(info.k[2], 359.5);
  EXPECT_EQ(info.p[6], 359.5);
  EXPECT_EQ(info.d._length, 5u);

  std::vector<float> ranges(720, 2.0F);
  const dds::LaserScan s = scanMessage(LidarModel{}, 10, ranges, 0);
  EXPECT_FLOAT_EQ(s.angle_min, static_cast<float>(-M_PI));
  EXPECT_NEAR(s.angle_max + s.angle_increment, M_PI, 1e-5);
  EXPECT_FLOAT_EQ(s.scan_time, 0.1F);
  EXPECT_EQ(s.ranges._length, 720u);
  EXPECT_STREQ(s.header.frame_id, "laser");

  const dds::PoseStamped g = groundTruthMessage({1, 2, M_PI / 2}, 0);
  EXPECT_NEAR(2 * std::atan2(g.pose.orientation.z, g.pose.orientation.w), M_PI / 2, 1e-12);
  EXPECT_STREQ(g.header.frame_id, "map");
}

std::string parseError(const std::vector<std::string>& args) {
  auto r = parseSimCommandLine(args, "/data");
  return std::holds_alternative<SimUsageError>(r) ? std::get<SimUsageError>(r).message : "(parsed)";
}

TEST(SimCommandLine, OptionsAndTheirErrors) {
  auto r = parseSimCommandLine(
      {"run", "--world", "procedural", "--rtf", "0.5", "--domain", "7", "--noise", "off", "--camera", "paper720"},
      "/data");
  ASSERT_TRUE(std::holds_alternative<SimOptions>(r)) << std::get<SimUsageError>(r).message;
  const SimOptions& o = std::get<SimOptions>(r);
  EXPECT_EQ(o.command, SimCommand::Run);
  EXPECT_EQ(o.realTimeFactor, 0.5);
  EXPECT_EQ(o.domain, 7u);
  EXPECT_EQ(o.world.dataDir, "/data");
  EXPECT_EQ(o.sim.camera.width, 720);
  EXPECT_EQ(o.sim.camera.noiseA, 0.0) << "--noise off holds whatever order --camera comes in";
  EXPECT_EQ(o.sim.lidar.sigma, 0.0);

  // The emulated drives' CAN end binds loopback unless told otherwise (SPEC section 8: exposure).
  EXPECT_EQ(o.canBind, "127.0.0.1");
  const auto bound = parseSimCommandLine({"run", "--can-udp", "20001", "20000", "--can-bind", "10.0.0.2"}, "/data");
  ASSERT_TRUE(std::holds_alternative<SimOptions>(bound)) << std::get<SimUsageError>(bound).message;
  EXPECT_EQ(std::get<SimOptions>(bound).canBind, "10.0.0.2");

  EXPECT_EQ(parseError({}), "a command is required (render, run, drive or route)");
  EXPECT_EQ(parseError({"fly"}), "unknown command 'fly' (expected render, run, drive or route)");
  EXPECT_EQ(parseError({"render", "--pose", "1", "two", "3", "--out", "x"}),
            "bad value for --pose: expected --pose X Y YAW (m, m, rad)");
  EXPECT_EQ(parseError({"render", "--rtf", "1", "--out", "x"}), "--rtf does not apply to render");
  EXPECT_EQ(parseError({"run", "--rtf", "-1"}),
            "bad value for --rtf: expected --rtf R (0.01..100, or 0 for as fast as possible)");
  EXPECT_EQ(parseError({"run", "--domain"}), "--domain expects a value: --domain N (0..232)");
  EXPECT_EQ(parseError({"drive"}), "--out DIR is required for drive");
  EXPECT_EQ(parseError({"route"}), "--out DIR is required for route");
  EXPECT_EQ(parseError({"route", "--rtf", "1", "--out", "r.txt"}), "--rtf does not apply to route");
  EXPECT_EQ(parseError({"run", "--bogus"}), "unknown option '--bogus'");
}

class TumFolder : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("explorb-tum-" + std::to_string(::getpid()));
  std::filesystem::path partial = std::filesystem::path(dir.string() + ".partial");
  void TearDown() override {
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(partial);
  }
};

TEST_F(TumFolder, CompleteFolderWithTheCameraPose) {
  RgbdImage img{cv::Mat(8, 8, CV_8UC3, cv::Scalar(10, 20, 30)), cv::Mat(8, 8, CV_16UC1, cv::Scalar(1000))};
  {
    auto r = TumRecorder::open(dir, CameraModel::kinect());
    ASSERT_TRUE(std::holds_alternative<std::unique_ptr<TumRecorder>>(r)) << std::get<std::string>(r);
    TumRecorder& rec = *std::get<std::unique_ptr<TumRecorder>>(r);
    EXPECT_FALSE(std::filesystem::exists(dir)) << "nothing at DIR until finish()";
    ASSERT_TRUE(rec.add(rt::kNanosPerSecond / 2, img, {1.0, 2.0, M_PI / 2}));
    ASSERT_EQ(rec.finish(), "");
  }
  ASSERT_TRUE(std::filesystem::exists(dir / "rgb/0.500000.png"));
  EXPECT_FALSE(std::filesystem::exists(partial));
  std::ifstream gt(dir / "groundtruth.txt");
  std::string line;
  while (std::getline(gt, line) && line[0] == '#') {
  }
  std::istringstream in(line);
  double t, x, y, z, qx, qy, qz, qw;
  in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  EXPECT_EQ(t, 0.5);
  // Facing +y, the camera 0.20 m ahead and 0.21 m up; the optical z axis along +y.
  EXPECT_NEAR(x, 1.0, 1e-6);
  EXPECT_NEAR(y, 2.2, 1e-6);
  EXPECT_NEAR(z, 0.21, 1e-6);
  const double zAxisY = 2 * (qy * qz - qw * qx);  // rotation matrix element (1, 2)
  EXPECT_NEAR(zAxisY, 1.0, 1e-6);
  std::ifstream assoc(dir / "associations.txt");
  std::getline(assoc, line);
  EXPECT_EQ(line, "0.500000 rgb/0.500000.png 0.500000 depth/0.500000.png");
}

TEST_F(TumFolder, AbandonedRecordingLeavesNothingAndExistingFoldersAreKept) {
  {
    auto r = TumRecorder::open(dir, CameraModel::kinect());
    ASSERT_TRUE(std::holds_alternative<std::unique_ptr<TumRecorder>>(r));
  }  // destroyed without finish(): interrupted
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_FALSE(std::filesystem::exists(partial));
  std::filesystem::create_directories(dir);
  auto again = TumRecorder::open(dir, CameraModel::kinect());
  ASSERT_TRUE(std::holds_alternative<std::string>(again));
  EXPECT_NE(std::get<std::string>(again).find("exists already"), std::string::npos);
}

}  // namespace
}  // namespace explorb::sim
