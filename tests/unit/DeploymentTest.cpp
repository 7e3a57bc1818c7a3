// The onboard deployment (its task table) runs intact, and its real-time tasks
// allocate nothing on the worker threads after start-up.
#include "firmware_app/topology/Deployment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "firmware_app/app/Report.hpp"
#include "firmware_app/config/ConfigLoader.hpp"
#include "tests/support/AllocCounter.hpp"

namespace explorb::app {
namespace {

// Threads of this process, from /proc/self/task; with a name prefix, only those so named.
std::size_t threadCount(const std::string& prefix = "") {
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(entry.path() / "comm");
    std::string name;
    std::getline(comm, name);
    if (name.rfind(prefix, 0) == 0) ++n;
  }
  return n;
}

Options quietOptions() {
  Options o;
  o.realtime.lockMemory = false;  // keep the test process light
  o.realtime.prefaultHeapMiB = 0;
  o.realtime.cpuLatencyQos = false;
  return o;
}

TEST(Deployment, TaskTableIsConsistent) {
  Deployment d(quietOptions());
  EXPECT_TRUE(d.scheduler().tableErrors().empty());
}

TEST(Deployment, PipelineIsIntactAndWorkersDoNotAllocate) {
  Deployment d(quietOptions());
  ASSERT_EQ(d.start(), "");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const rt::Scheduler& s = d.scheduler();
  const std::size_t threadsRunning = threadCount();
  EXPECT_EQ(threadCount("wq:"), s.workerCount()) << "exactly the table's workers";
  std::vector<std::uint64_t> before;
  for (std::size_t w = 0; w < s.workerCount(); ++w) before.push_back(test::allocationsOfThread(s.workerThreadId(w)));
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  for (std::size_t w = 0; w < s.workerCount(); ++w) {
    EXPECT_EQ(test::allocationsOfThread(s.workerThreadId(w)), before[w]) << "worker " << s.worker(w).name;
  }
  EXPECT_EQ(threadCount(), threadsRunning) << "no thread is created after start-up";
  d.stop();
  EXPECT_GE(d.heartbeat().beats(), 4u) << "the 10 Hz heartbeat ran through the 0.5 s";
  for (const Check& c : selfChecks(d, 0.5)) {
    if (c.what.find("released") != std::string::npos) continue;  // release counts: see the timing tests
    EXPECT_TRUE(c.ok) << c.what;
  }
}

// One entry changes the ORB settings for every user: the extractor tracking runs, and the scale
// pyramid local mapping, loop closing and graph extraction weigh observations by.
TEST(Deployment, OrbSettingsReachEveryUserFromOneConfigEntry) {
  auto parsed = parseConfig("slam: {orb: {features: 500, scale_factor: 1.5, levels: 4}}\n", "test.yaml");
  ASSERT_TRUE(std::holds_alternative<Options>(parsed));
  Options o = std::get<Options>(parsed);
  o.realtime = quietOptions().realtime;
  Deployment d(o);
  ASSERT_EQ(d.start(), "");
  d.stop();
  const slam::OrbExtractor& orb = d.tracking().extractor();
  EXPECT_EQ(orb.options().features, 500);
  int perLevel = 0;
  for (const int n : orb.featuresPerLevel()) perLevel += n;
  EXPECT_EQ(perLevel, 500) << "the extractor spreads 500 keypoints over its levels";
  ASSERT_EQ(orb.scales().size(), 4u);
  EXPECT_FLOAT_EQ(orb.scales()[1], 1.5F);
  const std::vector<float> expected = {1.0F, 1.0F / 2.25F, 1.0F / (2.25F * 2.25F), 1.0F / (2.25F * 2.25F * 2.25F)};
  for (const std::vector<float>* users :
       {&orb.invSigma2(), &d.localMapping().pyramid().invSigma2, &d.loopClosing().invSigma2(), &d.graph().invSigma2(),
        &d.tracking().tracker().invSigma2()}) {
    ASSERT_EQ(users->size(), expected.size());
    for (std::size_t l = 0; l < expected.size(); ++l) EXPECT_FLOAT_EQ((*users)[l], expected[l]) << "level " << l;
  }
  EXPECT_FLOAT_EQ(d.localMapping().pyramid().scales[3], 1.5F * 1.5F * 1.5F);
}

// The long jobs' slices come from the budgets of the tasks that run them (the task table).
TEST(Deployment, SlicesFollowTheTaskTablesBudgets) {
  Deployment d(quietOptions());
  ASSERT_EQ(d.start(), "");
  d.stop();
  EXPECT_DOUBLE_EQ(d.loopClosing().sliceMillis(), 0.75 * rt::toMillis(table::budgetOf("loop_closing")));
  EXPECT_DOUBLE_EQ(d.loopClosing().sliceMillis(), 1500) << "loop_closing's 2 s";
  EXPECT_EQ(d.graph().rebuildSlicePoints(), 20'000) << "graph_extraction's 100 ms";
  EXPECT_EQ(table::budgetOf("no_such_task"), 0);
}

TEST(Deployment, AMissionRouteThatCannotBeReadStopsTheStartUp) {
  Options o = quietOptions();
  o.mission.mode = MissionMode::Route;
  o.mission.route = "/nonexistent/route.yaml";
  Deployment d(o);
  const std::string err = d.start();
  EXPECT_NE(err.find("mission.route: /nonexistent/route.yaml: cannot open"), std::string::npos) << err;
  EXPECT_FALSE(d.scheduler().running()) << "nothing started";
}

TEST(Deployment, BasePoseFollowsTheCameraMount) {
  const CameraMount mount;
  const mapping::Pose2 start{1.0, 2.0, M_PI / 2};                    // facing +y
  mapping::Pose2 b = basePose(slam::SE3::Identity(), mount, start);  // the first camera frame: the start
  EXPECT_NEAR(b.x, 1.0, 1e-12);
  EXPECT_NEAR(b.y, 2.0, 1e-12);
  EXPECT_NEAR(b.yaw, M_PI / 2, 1e-12);
  // The camera 1 m further along its optical axis (map +y: from (1, 2.2) to (1, 3.2)), then turned
  // 90 deg to the left (about the optical -y, which is up): the base is 0.2 m behind it, facing -x.
  slam::SE3 Twc = slam::SE3::Identity();
  Twc.translation() = Eigen::Vector3d(0, 0, 1);
  Twc.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  b = basePose(Twc, mount, start);
  EXPECT_NEAR(b.x, 1.2, 1e-9);
  EXPECT_NEAR(b.y, 3.2, 1e-9);
  EXPECT_NEAR(std::abs(b.yaw), M_PI, 1e-9);
  // That camera in the map (the pose graph's vertices, rt/explorb/pose_graph and pose_graph.g2o):
  // at (1, 3.2), 0.21 m up, looking along map -x.
  const slam::SE3 Tmc = mapFromSlam(mount, start) * Twc;
  EXPECT_TRUE(Tmc.translation().isApprox(Eigen::Vector3d(1.0, 3.2, 0.21), 1e-9)) << Tmc.translation().transpose();
  EXPECT_TRUE((Tmc.linear() * Eigen::Vector3d::UnitZ()).isApprox(-Eigen::Vector3d::UnitX(), 1e-9))
      << "the optical axis";
}

}  // namespace
}  // namespace explorb::app
