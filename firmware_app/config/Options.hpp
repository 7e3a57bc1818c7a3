#pragma once
// The onboard binary's options: plain structs with defaults (basalt's habit), filled from a YAML
// file by loadConfig(). Every entry is documented in config/explorb.yaml.
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>

#include "firmware_app/slam/features/OrbExtractor.hpp"

namespace explorb::app {

struct RunOptions {
  double durationS{3.0};       // run.duration_s: how long --self-check runs (s); 0 with no --self-check = until Ctrl-C
  std::string outputDir;       // run.output_dir: where the run folder goes (trajectory.tum, pose_graph.g2o,
                               // timing.json, robot.json); "" = none
  double finishTimeoutS{120};  // run.finish_timeout_s: after the route, how long a loop's global BA may take to finish
};

// The choices of the configuration, each with its spelling in the file (kNames, indexed by value).
enum class ClockSource : std::uint8_t { Monotonic, RtClock };
enum class MissionMode : std::uint8_t { None, Route };
enum class CanTransport : std::uint8_t { None, Udp, SocketCan };
inline constexpr std::string_view kClockSourceNames[] = {"monotonic", "rt_clock"};
inline constexpr std::string_view kMissionModeNames[] = {"none", "route"};
inline constexpr std::string_view kCanTransportNames[] = {"none", "udp", "socketcan"};
[[nodiscard]] constexpr std::string_view nameOf(ClockSource v) { return kClockSourceNames[static_cast<int>(v)]; }
[[nodiscard]] constexpr std::string_view nameOf(MissionMode v) { return kMissionModeNames[static_cast<int>(v)]; }
[[nodiscard]] constexpr std::string_view nameOf(CanTransport v) { return kCanTransportNames[static_cast<int>(v)]; }

struct ClockOptions {
  ClockSource source{ClockSource::Monotonic};  // clock.source: monotonic (the robot) | rt_clock (follow the simulator's
                                               // rt/clock: mission, drives' protocol and stamps in simulation time)
  double lostAfterS{0.5};  // clock.lost_after_s: rt_clock silent this long (wall s) = the simulator is gone
};

struct MissionOptions {
  MissionMode mode{MissionMode::None};  // mission.mode: none (hold still) | route (drive mission.route's waypoints)
  std::string route;  // mission.route: a routes/route.yaml (aws route_manager) or "x y" lines, map frame
  double startX{0}, startY{0}, startYaw{0};  // mission.start_x, _y, _yaw: the base's start pose in the map (m, rad)
  double maxLinear{0.2}, maxAngular{0.5};    // mission.max_linear (m/s), max_angular (rad/s): the paper's limits
  double lostTimeoutS{10};                   // mission.lost_timeout_s: tracking LOST this long (sim s) ends the mission
};

struct RealtimeOptions {
  bool lockMemory{true};              // realtime.lock_memory: mlockall at start-up
  std::uint32_t prefaultHeapMiB{64};  // realtime.prefault_heap_mib: heap touched at start-up
  bool schedFifo{true};               // realtime.sched_fifo: use the task table's SCHED_FIFO priorities
  bool cpuAffinity{true};             // realtime.cpu_affinity: use the task table's CPU pinning
  bool cpuLatencyQos{true};           // realtime.cpu_latency_qos: hold /dev/cpu_dma_latency at 0
};

struct DdsOptions {
  std::uint32_t domainId{0};  // dds.domain_id: DDS domain (0..232)
  std::string deploymentXml;  // dds.deployment_xml: Cyclone XML fragment or file:// URI applied over the
                              // embedded localhost-only configuration ("" = none; CYCLONEDDS_URI goes last)
};

struct CanOptions {
  CanTransport transport{CanTransport::None};  // can.transport: none | udp (cannelloni) | socketcan
  std::string interface { "can0" };            // can.interface: SocketCAN interface
  std::string udpLocalHost{"127.0.0.1"};       // can.udp_local_host: the address this end binds (only loopback
                                               // by default: the drives' bus is not for the network to see)
  std::uint32_t udpLocalPort{20000};           // can.udp_local_port: where this end listens
  std::string udpRemoteHost{"127.0.0.1"};      // can.udp_remote_host: the peer (simulator, cannelloni)
  std::uint32_t udpRemotePort{20001};          // can.udp_remote_port
  std::uint32_t leftNode{1};                   // can.left_node: CANopen node id of the left drive
  std::uint32_t rightNode{2};                  // can.right_node
  double countsPerRev{4096};                   // can.counts_per_rev: encoder counts per wheel revolution
};

// The RGB-D camera (SPEC section 6: the Kinect v1 of the paper's runs).
struct CameraOptions {
  int width{640}, height{480};  // camera.width, .height: the frame size (px); frames of another size are refused
  double fx{525}, fy{525}, cx{319.5}, cy{239.5};  // camera.fx, .fy, .cx, .cy: the pinhole (px)
  double baseline{0.0762};  // camera.baseline: the depth's virtual stereo baseline (m; bf = baseline * fx)
};

struct SlamOptions {
  bool enabled{false};  // slam.enabled: track the RGB-D camera from DDS (rt/camera/{color,depth}/image_raw)
  // slam.orb.features, .scale_factor, .levels, .fast_threshold, .fast_min_threshold: the extractor's,
  // and the scale pyramid every observation is weighted by (slam/features/ScalePyramid.hpp).
  slam::OrbOptions orb;
  std::string vocabulary;    // slam.vocabulary: the ORB vocabulary file; empty: the shipped one; none: no
                             // place recognition (no relocalisation, no loop closing)
  bool wheelOdometry{true};  // slam.wheel_odometry: the drives' odometry predicts, constrains and gates
                             // tracking (slam/tracking/OdometryPrior.hpp) when the drives run
};

struct Options {
  RunOptions run;
  RealtimeOptions realtime;
  DdsOptions dds;
  CanOptions can;
  CameraOptions camera;
  SlamOptions slam;
  ClockOptions clock;
  MissionOptions mission;

  void print(std::ostream& os) const;
};

}  // namespace explorb::app
