// Tests of firmware_app/telemetry, thread-free: each writer's message read back by a reader of its
// topic in the same process (Cyclone DDS, one participant on a domain of its own): every field of
// the sample arrives where the message says; the pose graph goes into the map frame with keyframe
// ids on its edges; without a participant nothing is written and nothing is counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "firmware_app/telemetry/PoseGraphWriter.hpp"
#include "firmware_app/telemetry/RobotTelemetry.hpp"

namespace explorb::telemetry {
namespace {

constexpr std::uint32_t kDomain = 207;  // this test's own
constexpr dds_duration_t kWait = DDS_SECS(5);

const dds::Participant& participant() {
  static const dds::Participant p = [] {
    auto r = dds::Participant::create({kDomain, {}});
    if (auto* s = std::get_if<dds::Status>(&r)) ADD_FAILURE() << s->message();
    return std::move(std::get<dds::Participant>(r));
  }();
  return p;
}

template <typename M>
dds::Reader<M> readerOf(std::string_view topic) {
  auto r = dds::Reader<M>::create(participant(), topic, dds::qosOf(topic));
  EXPECT_TRUE(std::holds_alternative<dds::Reader<M>>(r));
  return std::move(std::get<dds::Reader<M>>(r));
}

// The one sample the reader has within kWait, through `check`.
template <typename M, typename Check>
void expectOne(dds::Reader<M>& reader, Check check) {
  ASSERT_TRUE(reader.waitForData(kWait)) << "nothing arrived";
  std::size_t seen = 0;
  (void)reader.take([&](const M& m, const dds_sample_info_t&) {
    ++seen;
    check(m);
  });
  EXPECT_EQ(seen, 1u);
}

constexpr rt::WorkerSpec kWorkers[] = {{"wq:t", 0, -1, 256 * 1024}};
constexpr rt::TaskSpec kTasks[] = {
    {"tick", "wq:t", rt::Trigger::Periodic, 10 * rt::kNanosPerMilli, 2 * rt::kNanosPerMilli, 0}};

TEST(Telemetry, StateTimingAndHealthArriveAsSampled) {
  auto state = readerOf<dds::State>("rt/explorb/state");
  auto timing = readerOf<dds::Timing>("rt/explorb/timing");
  auto health = readerOf<dds::Health>("rt/explorb/health");
  const rt::Scheduler scheduler(kWorkers, kTasks);  // never started: its statistics are zero
  RobotTelemetry out(&participant(), scheduler.taskCount());

  StateSample s;
  s.stamp = 12 * rt::kNanosPerSecond + 5;
  s.missionState = 2;
  s.trackingState = 1;
  s.x = 1.5;
  s.y = -2;
  s.yaw = M_PI / 2;
  s.v = 0.2;
  s.w = -0.1;
  s.distance = 7.25;
  s.keyframes = 40;
  s.mapPoints = 3000;
  s.loopClosures = 2;
  s.framesDropped = 9;
  out.writeState(s);
  expectOne(state, [&](const dds::State& m) {
    EXPECT_EQ(m.header.stamp.sec, 12);
    EXPECT_EQ(m.header.stamp.nanosec, 5u);
    EXPECT_STREQ(m.header.frame_id, "map");
    EXPECT_EQ(m.mission_state, 2);
    EXPECT_EQ(m.tracking_state, 1);
    EXPECT_DOUBLE_EQ(m.pose.position.x, 1.5);
    EXPECT_DOUBLE_EQ(m.pose.position.y, -2);
    EXPECT_NEAR(2 * std::atan2(m.pose.orientation.z, m.pose.orientation.w), M_PI / 2, 1e-12) << "yaw as a quaternion";
    EXPECT_DOUBLE_EQ(m.velocity.linear.x, 0.2);
    EXPECT_DOUBLE_EQ(m.velocity.angular.z, -0.1);
    EXPECT_DOUBLE_EQ(m.distance_travelled, 7.25);
    EXPECT_EQ(m.keyframes, 40u);
    EXPECT_EQ(m.map_points, 3000u);
    EXPECT_EQ(m.loop_closures, 2u);
    EXPECT_EQ(m.frames_dropped, 9u);
  });

  out.writeTiming(s.stamp, scheduler);
  expectOne(timing, [&](const dds::Timing& m) {
    ASSERT_EQ(m.tasks._length, 1u);
    EXPECT_STREQ(m.tasks._buffer[0].name, "tick");
    EXPECT_EQ(m.tasks._buffer[0].budget_ns, 2 * rt::kNanosPerMilli);
    EXPECT_EQ(m.tasks._buffer[0].runs, 0u);
  });

  HealthSample h;
  h.stamp = s.stamp;
  h.drives[0] = {1, 2, true, 0, 0};
  h.drives[1] = {2, 3, true, 4, 0x2310};
  h.sensors[0] = {"rt/camera/color/image_raw", 0.0, 100, 1, 3};
  h.sensors[1] = {"rt/scan", 0.05, 50, 0, 2};
  h.faults = 5;
  h.canErrorFrames = 11;
  out.writeHealth(h);
  expectOne(health, [&](const dds::Health& m) {
    ASSERT_EQ(m.drives._length, 2u);
    EXPECT_EQ(m.drives._buffer[1].node_id, 2);
    EXPECT_EQ(m.drives._buffer[1].state, 3) << "DRIVE_FAULT";
    EXPECT_EQ(m.drives._buffer[1].emcy_count, 4u);
    EXPECT_EQ(m.drives._buffer[1].last_emcy_code, 0x2310);
    ASSERT_EQ(m.sensors._length, 2u);
    EXPECT_STREQ(m.sensors._buffer[1].name, "rt/scan");
    EXPECT_DOUBLE_EQ(m.sensors._buffer[1].age, 0.05);
    EXPECT_EQ(m.sensors._buffer[0].dropped, 3u);
    EXPECT_EQ(m.faults, 5u);
    EXPECT_EQ(m.can_error_frames, 11u);
  });
  EXPECT_EQ(out.counters().published.load(), 3u);
  EXPECT_EQ(out.counters().failed.load(), 0u);
}

TEST(Telemetry, PoseGraphGoesIntoTheMapWithKeyframeIds) {
  auto reader = readerOf<dds::PoseGraph>("rt/explorb/pose_graph");
  std::string refused;
  PoseGraphWriter writer(&participant(), &refused);
  ASSERT_TRUE(writer.active()) << refused;
  formats::PoseGraph g;
  g.vertices.push_back({10, Eigen::Isometry3d::Identity(), false});
  Eigen::Isometry3d second = Eigen::Isometry3d::Identity();
  second.translation() = Eigen::Vector3d(0, 0, 1);
  g.vertices.push_back({12, second, true});
  formats::Edge e;
  e.from = 0;
  e.to = 1;
  e.kind = formats::EdgeKind::Odometry;
  e.weight = 3.5;
  e.sharedObservations = 80;
  g.edges.push_back(e);
  Eigen::Isometry3d Tms = Eigen::Isometry3d::Identity();
  Tms.translation() = Eigen::Vector3d(1, 2, 0);
  ASSERT_TRUE(writer.write(g, Tms, std::log(2.0), 1.5, 3 * rt::kNanosPerSecond));
  expectOne(reader, [&](const dds::PoseGraph& m) {
    EXPECT_STREQ(m.header.frame_id, "map");
    ASSERT_EQ(m.vertices._length, 2u);
    EXPECT_EQ(m.vertices._buffer[1].id, 12u);
    EXPECT_DOUBLE_EQ(m.vertices._buffer[1].pose.position.x, 1);
    EXPECT_DOUBLE_EQ(m.vertices._buffer[1].pose.position.z, 1) << "the map-frame transform applied";
    EXPECT_TRUE(m.vertices._buffer[1].hallucinated);
    ASSERT_EQ(m.edges._length, 1u);
    EXPECT_EQ(m.edges._buffer[0].from_id, 10u) << "keyframe ids, not vertex indices";
    EXPECT_EQ(m.edges._buffer[0].to_id, 12u);
    EXPECT_DOUBLE_EQ(m.edges._buffer[0].weight, 3.5);
    EXPECT_DOUBLE_EQ(m.log_spanning_trees, std::log(2.0));
    EXPECT_DOUBLE_EQ(m.d_optimality, 1.5);
  });
}

TEST(Telemetry, WithoutAParticipantNothingIsWrittenOrCounted) {
  const rt::Scheduler scheduler(kWorkers, kTasks);
  RobotTelemetry out(nullptr, scheduler.taskCount());
  out.writeState({});
  out.writeTiming(0, scheduler);
  out.writeHealth({});
  EXPECT_EQ(out.counters().published.load() + out.counters().failed.load(), 0u);
  PoseGraphWriter writer(nullptr);
  EXPECT_FALSE(writer.active());
  EXPECT_FALSE(writer.write({}, Eigen::Isometry3d::Identity(), 0, 0, 0));
}

}  // namespace
}  // namespace explorb::telemetry
