// telemetry: each run reads navigation's mission status and health's report into plain samples and
// writes rt/explorb/state; every fifth run (the first included) also rt/explorb/timing and
// rt/explorb/health. The tasks it reads are live (SightRig: tracking on a rendered wall, scans,
// emulated drives, navigation following a route; health beside them), run by the test; what it
// writes is read back on the same loopback participant (domain 218). Without a participant it
// writes nothing and counts nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "drivers/dds/Endpoint.hpp"
#include "drivers/dds/Topics.hpp"
#include "firmware_app/tasks/HealthTask.hpp"
#include "firmware_app/tasks/TelemetryTask.hpp"
#include "firmware_app/topology/TaskTable.hpp"
#include "tests/unit/tasks/SightRig.hpp"
#include "tests/unit/tasks/TaskRigs.hpp"
#include "tests/unit/tasks/TaskTestSupport.hpp"

namespace explorb::app {
namespace {

constexpr std::uint32_t kDomain = 218;

template <typename M>
dds::Reader<M> readerOf(const dds::Participant& p, std::string_view topic) {
  auto r = dds::Reader<M>::create(p, topic, dds::qosOf(topic));
  if (auto* s = std::get_if<dds::Status>(&r)) ADD_FAILURE() << s->message();
  return std::move(std::get<dds::Reader<M>>(r));
}

// What the test knew when telemetry ran, and what came back (copied: samples are loaned in take()).
struct Inputs {
  rt::Nanos stamp{0};
  double distance{0};
  std::uint64_t keyframes{0}, mapPoints{0}, scansReceived{0}, framesPublished{0};
  int trackingState{0};
  std::uint32_t faults{0};
};
struct StateMsg {
  rt::Nanos stamp{0};
  std::string frame;
  int missionState{0}, trackingState{0};
  double x{0}, y{0}, yaw{0}, v{0}, distance{0};
  std::uint32_t keyframes{0}, mapPoints{0};
};
struct TimingMsg {
  std::vector<std::string> names;
  std::vector<std::int64_t> budgets;
};
struct HealthMsg {
  std::vector<int> nodes, states;
  std::vector<bool> alive;
  std::vector<std::string> sensors;
  std::vector<std::uint64_t> received;
  double scanAge{0};
  std::uint32_t faults{0};
};

rt::Nanos stampOf(const dds::Time& t) { return rt::Nanos{t.sec} * rt::kNanosPerSecond + t.nanosec; }

TEST(TelemetryTask, WritesStateEveryRunAndTimingAndHealthEveryFifth) {
  auto participant = tasktest::loopback(kDomain);
  ASSERT_TRUE(std::holds_alternative<dds::Participant>(participant)) << std::get<dds::Status>(participant).message();
  tasktest::SightRig rig(std::move(std::get<dds::Participant>(participant)), {{3.0, 2.0}});  // 2 m ahead
  ASSERT_TRUE(rig.camera && rig.scans && rig.feed.ok());
  ASSERT_TRUE(std::holds_alternative<dds::Writer<dds::LaserScan>>(rig.scanWriter));
  HealthTask health(rig.drives.motor, rig.nav, nullptr, rig.scans.get(), rig.tracking, rig.drives.clock, 1.0);
  const rt::Scheduler scheduler(table::kWorkers, table::kTasks);  // never started
  ASSERT_TRUE(scheduler.tableErrors().empty());
  TelemetryTask task(&rig.participant, scheduler, rig.nav, health, rig.tracking, rig.camera.get(), rig.scans.get());
  auto stateReader = readerOf<dds::State>(rig.participant, "rt/explorb/state");
  auto timingReader = readerOf<dds::Timing>(rig.participant, "rt/explorb/timing");
  auto healthReader = readerOf<dds::Health>(rig.participant, "rt/explorb/health");
  std::vector<StateMsg> states;
  std::vector<TimingMsg> timings;
  std::vector<HealthMsg> reports;
  auto receive = [&] {
    (void)stateReader.take([&](const dds::State& m, const dds_sample_info_t&) {
      states.push_back({stampOf(m.header.stamp), m.header.frame_id, m.mission_state, m.tracking_state,
                        m.pose.position.x, m.pose.position.y,
                        2 * std::atan2(m.pose.orientation.z, m.pose.orientation.w), m.velocity.linear.x,
                        m.distance_travelled, m.keyframes, m.map_points});
    });
    (void)timingReader.take([&](const dds::Timing& m, const dds_sample_info_t&) {
      TimingMsg t;
      for (std::uint32_t i = 0; i < m.tasks._length; ++i) {
        t.names.emplace_back(m.tasks._buffer[i].name);
        t.budgets.push_back(m.tasks._buffer[i].budget_ns);
      }
      timings.push_back(std::move(t));
    });
    (void)healthReader.take([&](const dds::Health& m, const dds_sample_info_t&) {
      HealthMsg h;
      for (std::uint32_t i = 0; i < m.drives._length; ++i) {
        h.nodes.push_back(m.drives._buffer[i].node_id);
        h.states.push_back(m.drives._buffer[i].state);
        h.alive.push_back(m.drives._buffer[i].heartbeat_ok);
      }
      for (std::uint32_t i = 0; i < m.sensors._length; ++i) {
        h.sensors.emplace_back(m.sensors._buffer[i].name);
        h.received.push_back(m.sensors._buffer[i].received);
      }
      if (m.sensors._length == 2) h.scanAge = m.sensors._buffer[1].age;
      h.faults = m.faults;
      reports.push_back(std::move(h));
    });
  };

  // Drives enabled, tracking initialised on the wall, navigation driving towards the waypoint.
  for (int i = 0; i < 40; ++i) {
    (void)rig.step(true);
    health.run(rt::TaskContext{rig.drives.now(), rig.drives.now()});
  }
  ASSERT_EQ(rig.tracking.counters().state.load(), static_cast<int>(slam::TrackingState::Ok));
  ASSERT_GT(health.distance(), 0.0) << "the wheels turned";

  // Six telemetry runs, each after a navigation period and a health run (its status and report
  // left for telemetry, their one reader).
  std::vector<Inputs> inputs;
  for (int k = 0; k < 6; ++k) {
    (void)rig.step(true, false);
    const rt::Nanos now = rig.drives.now();
    health.run(rt::TaskContext{now, now});
    const SlamCounters& c = rig.tracking.counters();
    inputs.push_back({now, health.distance(), c.keyframes.load(), c.mapPoints.load(), rig.scans->received(),
                      rig.camera->counters().published, c.state.load(), health.faults()});
    task.run(rt::TaskContext{now, now});
    const std::size_t fifths = k < 5 ? 1 : 2;
    ASSERT_TRUE(tasktest::pollUntil([&] {
      receive();
      return states.size() == inputs.size() && timings.size() == fifths && reports.size() == fifths;
    })) << "run "
        << k << ": " << states.size() << " states, " << timings.size() << " timings, " << reports.size() << " health";
  }
  receive();
  EXPECT_EQ(states.size(), 6u);
  EXPECT_EQ(timings.size(), 2u) << "the first run and the sixth";
  EXPECT_EQ(reports.size(), 2u);
  EXPECT_EQ(task.published(), 10u);
  EXPECT_EQ(task.failed(), 0u);

  for (std::size_t k = 0; k < states.size() && k < inputs.size(); ++k) {
    const StateMsg& m = states[k];
    const Inputs& in = inputs[k];
    EXPECT_EQ(m.stamp, in.stamp) << "run " << k << ": health's report, stamped with the mission clock";
    EXPECT_EQ(m.frame, "map");
    EXPECT_EQ(m.missionState, static_cast<int>(MissionState::Exploring)) << "run " << k;
    EXPECT_EQ(m.trackingState, in.trackingState);
    // The base in the map from the SLAM's pose: the view never moves, so the start pose.
    EXPECT_NEAR(m.x, 1.0, 0.05) << "run " << k;
    EXPECT_NEAR(m.y, 2.0, 0.05) << "run " << k;
    EXPECT_NEAR(m.yaw, 0.0, 0.05) << "run " << k;
    EXPECT_GT(m.v, 0.05) << "run " << k << ": driving forwards";
    EXPECT_DOUBLE_EQ(m.distance, in.distance) << "run " << k;
    EXPECT_EQ(m.keyframes, in.keyframes);
    EXPECT_EQ(m.mapPoints, in.mapPoints);
  }
  EXPECT_GE(states.back().keyframes, 1u) << "tracking made its first keyframe";
  EXPECT_GT(states.back().mapPoints, 100u);
  EXPECT_GT(states.back().distance, states.front().distance) << "the base kept driving";

  for (const TimingMsg& t : timings) {
    ASSERT_EQ(t.names.size(), scheduler.taskCount());
    for (std::size_t i = 0; i < t.names.size(); ++i) {
      EXPECT_EQ(t.names[i], table::kTasks[i].name);
      EXPECT_EQ(t.budgets[i], table::kTasks[i].budget) << t.names[i];
    }
  }
  for (std::size_t r = 0; r < reports.size(); ++r) {
    const HealthMsg& h = reports[r];
    const Inputs& in = inputs[r == 0 ? 0 : 5];
    ASSERT_EQ(h.nodes.size(), 2u);
    EXPECT_EQ(h.nodes[0], 1);
    EXPECT_EQ(h.nodes[1], 2);
    EXPECT_EQ(h.states[0], 2) << "DRIVE_ENABLED";
    EXPECT_EQ(h.states[1], 2) << "DRIVE_ENABLED";
    EXPECT_TRUE(h.alive[0] && h.alive[1]);
    ASSERT_EQ(h.sensors.size(), 2u);
    EXPECT_EQ(h.sensors[0], "rt/camera/color/image_raw");
    EXPECT_EQ(h.received[0], in.framesPublished);
    EXPECT_EQ(h.sensors[1], "rt/scan");
    EXPECT_EQ(h.received[1], in.scansReceived);
    EXPECT_NEAR(h.scanAge, 0.05, 1e-9) << "the scan of the period's start, health at its end";
    EXPECT_EQ(h.faults, in.faults);
    EXPECT_EQ(h.faults, 0u);
  }
}

TEST(TelemetryTask, WithoutAParticipantNothingIsWrittenOrCounted) {
  tasktest::IdleSlam slam;
  rt::SimClock mission;
  MotorControlTask motor{nullptr, can::BaseControllerOptions{}};
  NavigationTask navigation(slam.tracking, nullptr, mission, motor, nullptr, {}, 5.0);
  HealthTask health(motor, navigation, nullptr, nullptr, slam.tracking, mission, 1.0);
  const rt::Scheduler scheduler(table::kWorkers, table::kTasks);
  TelemetryTask task(nullptr, scheduler, navigation, health, slam.tracking, nullptr, nullptr);
  for (int k = 0; k < 6; ++k) {
    const rt::Nanos now = tasktest::ms(200) * k;
    (void)mission.advanceTo(now);
    navigation.run(rt::TaskContext{now, now});
    health.run(rt::TaskContext{now, now});
    task.run(rt::TaskContext{now, now});
  }
  EXPECT_EQ(task.published(), 0u);
  EXPECT_EQ(task.failed(), 0u);
}

}  // namespace
}  // namespace explorb::app
