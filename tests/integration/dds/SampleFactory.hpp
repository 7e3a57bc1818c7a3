#pragma once
// Deterministic samples of every topic type for the DDS integration tests: make(k) builds sample
// number k (sequences borrow storage owned here), matches(sample, k) checks a received one field
// by field where it matters, so a wrong layout or a mangled field cannot pass.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/dds/Endpoint.hpp"

namespace explorb::test {

using namespace explorb::dds;

inline Header header(std::int32_t k, const char* frame) {
  Header h{};
  h.stamp.sec = k;
  h.stamp.nanosec = 500;
  h.frame_id = const_cast<char*>(frame);
  return h;
}
inline Pose identity(double x) {
  Pose p{};
  p.position.x = x;
  p.orientation.w = 1.0;
  return p;
}
inline bool stampIs(const Header& h, std::int32_t k, const char* frame) {
  return h.stamp.sec == k && h.stamp.nanosec == 500 && std::strcmp(h.frame_id, frame) == 0;
}

struct Samples {
  static constexpr std::uint32_t kW = 64, kH = 48;
  std::vector<std::uint8_t> rgb, depth;
  std::vector<double> d = std::vector<double>(5, 0.0);
  std::vector<float> ranges;
  std::vector<std::int8_t> grid;
  std::vector<explorb_msgs_msg_dds__PoseGraphVertex_> vertices;
  std::vector<explorb_msgs_msg_dds__PoseGraphEdge_> edges;
  std::vector<geometry_msgs_msg_dds__Point_> path;
  std::vector<explorb_msgs_msg_dds__FrontierCandidate_> candidates;
  std::vector<explorb_msgs_msg_dds__TaskTiming_> tasks;
  std::vector<explorb_msgs_msg_dds__DriveHealth_> drives;
  std::vector<explorb_msgs_msg_dds__SensorHealth_> sensors;

  static std::uint8_t colorByte(std::size_t i, std::int32_t k) {
    return static_cast<std::uint8_t>(i * 7 + static_cast<std::size_t>(k));
  }

  Image color(std::int32_t k) {
    rgb.resize(kW * kH * 3);
    for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = colorByte(i, k);
    Image m{};
    m.header = header(k, "camera_link");
    m.height = kH;
    m.width = kW;
    m.encoding = const_cast<char*>("rgb8");
    m.step = kW * 3;
    borrow(m.data, rgb.data(), static_cast<std::uint32_t>(rgb.size()));
    return m;
  }
  static bool matches(const Image& m, std::int32_t k) {
    if (!stampIs(m.header, k, "camera_link") || m.width != kW || m.height != kH || m.step != kW * 3) return false;
    if (std::strcmp(m.encoding, "rgb8") != 0 || m.data._length != kW * kH * 3) return false;
    for (std::size_t i = 0; i < m.data._length; ++i) {
      if (m.data._buffer[i] != colorByte(i, k)) return false;
    }
    return true;
  }
  CameraInfo cameraInfo(std::int32_t k) {
    CameraInfo m{};
    m.header = header(k, "camera_link");
    m.width = 640;
    m.height = 480;
    m.distortion_model = const_cast<char*>("plumb_bob");
    borrow(m.d, d.data(), 5);
    const double K[9] = {525, 0, 319.5, 0, 525, 239.5, 0, 0, 1};
    std::memcpy(m.k, K, sizeof K);
    m.r[0] = m.r[4] = m.r[8] = 1;
    m.p[0] = m.p[5] = 525;
    m.p[2] = 319.5;
    m.p[6] = 239.5;
    m.p[10] = 1;
    return m;
  }
  static bool matches(const CameraInfo& m, std::int32_t k) {
    return stampIs(m.header, k, "camera_link") && m.width == 640 && m.k[2] == 319.5 && m.k[5] == 239.5 &&
           m.p[10] == 1 && m.d._length == 5 && std::strcmp(m.distortion_model, "plumb_bob") == 0;
  }
  LaserScan scan(std::int32_t k) {
    ranges.resize(720);
    for (std::size_t i = 0; i < ranges.size(); ++i)
      ranges[i] = 1.0F + 0.01F * static_cast<float>(i) + static_cast<float>(k);
    LaserScan m{};
    m.header = header(k, "laser");
    m.angle_min = -3.14159265F;
    m.angle_increment = 2 * 3.14159265F / 720;
    m.angle_max = m.angle_min + 719 * m.angle_increment;
    m.scan_time = 0.1F;
    m.range_min = 0.1F;
    m.range_max = 15.0F;
    borrow(m.ranges, ranges.data(), 720);
    return m;
  }
  static bool matches(const LaserScan& m, std::int32_t k) {
    return stampIs(m.header, k, "laser") && m.ranges._length == 720 && m.intensities._length == 0 &&
           m.ranges._buffer[719] == 1.0F + 0.01F * 719.0F + static_cast<float>(k) && m.range_max == 15.0F;
  }
  Clock clock(std::int32_t k) {
    Clock m{};
    m.clock.sec = k;
    m.clock.nanosec = 42;
    return m;
  }
  static bool matches(const Clock& m, std::int32_t k) { return m.clock.sec == k && m.clock.nanosec == 42; }
  PoseStamped groundTruth(std::int32_t k) {
    PoseStamped m{};
    m.header = header(k, "map");
    m.pose = identity(0.5 * k);
    return m;
  }
  static bool matches(const PoseStamped& m, std::int32_t k) {
    return stampIs(m.header, k, "map") && m.pose.position.x == 0.5 * k && m.pose.orientation.w == 1.0;
  }
  Twist twist(std::int32_t k) {
    Twist m{};
    m.linear.x = 0.01 * k;
    m.angular.z = -0.5;
    return m;
  }
  static bool matches(const Twist& m, std::int32_t k) { return m.linear.x == 0.01 * k && m.angular.z == -0.5; }
  State state(std::int32_t k) {
    State m{};
    m.header = header(k, "map");
    m.mission_state = 1;
    m.tracking_state = 1;
    m.pose = identity(1.0);
    m.keyframes = static_cast<std::uint32_t>(k);
    m.loop_closures = 3;
    m.frames_dropped = 11;
    return m;
  }
  static bool matches(const State& m, std::int32_t k) {
    return stampIs(m.header, k, "map") && m.keyframes == static_cast<std::uint32_t>(k) && m.loop_closures == 3 &&
           m.frames_dropped == 11 && m.mission_state == 1 && m.pose.position.x == 1.0;
  }
  OccupancyGrid map(std::int32_t k) {
    grid.resize(20 * 10);
    for (std::size_t i = 0; i < grid.size(); ++i) grid[i] = static_cast<std::int8_t>(static_cast<int>(i % 102) - 1);
    OccupancyGrid m{};
    m.header = header(k, "map");
    m.info.resolution = 0.05F;
    m.info.width = 20;
    m.info.height = 10;
    m.info.origin = identity(-1.0);
    borrow(m.data, grid.data(), 200);
    return m;
  }
  static bool matches(const OccupancyGrid& m, std::int32_t k) {
    if (!stampIs(m.header, k, "map") || m.info.width != 20 || m.data._length != 200 || m.info.resolution != 0.05F)
      return false;
    for (std::size_t i = 0; i < 200; ++i) {
      if (m.data._buffer[i] != static_cast<std::int8_t>(static_cast<int>(i % 102) - 1)) return false;
    }
    return true;
  }
  PoseGraph poseGraph(std::int32_t k) {
    vertices.assign(3, {});
    for (std::uint32_t i = 0; i < 3; ++i) vertices[i] = {i, identity(i), false};
    edges.assign(2, {});
    edges[0] = {0, 1, 1, 2.5 * k, 120};
    edges[1] = {1, 2, 2, 0.75, 60};
    PoseGraph m{};
    m.header = header(k, "map");
    borrow(m.vertices, vertices.data(), 3);
    borrow(m.edges, edges.data(), 2);
    m.log_spanning_trees = 1.25;
    m.d_optimality = 0.5;
    return m;
  }
  static bool matches(const PoseGraph& m, std::int32_t k) {
    return stampIs(m.header, k, "map") && m.vertices._length == 3 && m.edges._length == 2 &&
           m.vertices._buffer[2].pose.position.x == 2.0 && m.edges._buffer[0].weight == 2.5 * k &&
           m.edges._buffer[1].kind == 2 && m.edges._buffer[1].shared_observations == 60 && m.log_spanning_trees == 1.25;
  }
  Frontiers frontiers(std::int32_t k) {
    path.assign(3, {});
    for (std::size_t i = 0; i < 3; ++i) path[i] = {static_cast<double>(i), 1.0, 0.0};
    candidates.assign(2, {});
    for (std::uint32_t i = 0; i < 2; ++i) {
      candidates[i] = {};
      candidates[i].id = i;
      candidates[i].position = {2.0 + i, 1.0, 0.0};
      candidates[i].utility = 0.1 * (i + 1);
      borrow(candidates[i].path, path.data(), 3);
    }
    Frontiers m{};
    m.header = header(k, "map");
    borrow(m.candidates, candidates.data(), 2);
    m.chosen_id = 1;
    m.decision_time_ns = 123456;
    return m;
  }
  static bool matches(const Frontiers& m, std::int32_t k) {
    return stampIs(m.header, k, "map") && m.candidates._length == 2 && m.chosen_id == 1 &&
           m.candidates._buffer[1].position.x == 3.0 && m.candidates._buffer[1].path._length == 3 &&
           m.candidates._buffer[1].path._buffer[2].x == 2.0 && m.decision_time_ns == 123456;
  }
  Timing timing(std::int32_t k) {
    tasks.assign(2, {});
    tasks[0].name = const_cast<char*>("heartbeat");
    tasks[0].runs = static_cast<std::uint64_t>(k);
    tasks[1].name = const_cast<char*>("demo_producer");
    tasks[1].p99_ns = 1000;
    Timing m{};
    m.header = header(k, "");
    borrow(m.tasks, tasks.data(), 2);
    return m;
  }
  static bool matches(const Timing& m, std::int32_t k) {
    return stampIs(m.header, k, "") && m.tasks._length == 2 &&
           std::strcmp(m.tasks._buffer[1].name, "demo_producer") == 0 &&
           m.tasks._buffer[0].runs == static_cast<std::uint64_t>(k) && m.tasks._buffer[1].p99_ns == 1000;
  }
  Health health(std::int32_t k) {
    drives.assign(2, {});
    drives[0] = {1, 2, true, 0, 0};
    drives[1] = {2, 3, false, 4, 0x8130};
    sensors.assign(1, {});
    sensors[0] = {const_cast<char*>("rt/scan"), 0.05, 100, 2, 1};
    Health m{};
    m.header = header(k, "");
    borrow(m.drives, drives.data(), 2);
    borrow(m.sensors, sensors.data(), 1);
    m.faults = 5;
    return m;
  }
  static bool matches(const Health& m, std::int32_t k) {
    return stampIs(m.header, k, "") && m.drives._length == 2 && m.drives._buffer[1].last_emcy_code == 0x8130 &&
           m.sensors._length == 1 && std::strcmp(m.sensors._buffer[0].name, "rt/scan") == 0 &&
           m.sensors._buffer[0].rejected == 2 && m.faults == 5;
  }
  Command command(std::int32_t k) {
    Command m{};
    m.header = header(k, "");
    m.command = static_cast<std::uint8_t>(CommandKind::Start);
    m.sequence_number = static_cast<std::uint32_t>(k);
    return m;
  }
  static bool matches(const Command& m, std::int32_t k) {
    return stampIs(m.header, k, "") && m.command == 1 && m.sequence_number == static_cast<std::uint32_t>(k);
  }
};

}  // namespace explorb::test
