#pragma once
// navigation (SPEC section 3: 10 Hz, budget 20 ms, wq:nav): the mission's velocity. Takes the
// newest SLAM pose (converted from the camera to the base), the depth obstacles camera_input made
// of that pose's frame (placed at that pose), the newest lidar scan and the mission clock
// (simulation time under clock.source rt_clock), runs the route follower (mission/RouteFollower:
// occupancy grids from the scans and the depth, A*, a path tracker) and commands motor_control.
// It stops the base whenever it cannot see: the pose or the scan older than kStaleS (or stamped
// ahead of the clock), tracking not OK, or health asking for a stop; not seeing while it follows
// the route is a halt (zero in motor_control's next cycle, not down the ramp). Tracking LOST starts
// the recovery (SPEC section 5) on the odometry's dead reckoning (tracking tries every frame from
// it, and by relocalisation; navigation/Recovery): a half turn in place, on in the direction it was
// turning, so the camera sees another side; then a detour to the keyframe within 2 m that sees the
// most map points (Tracker::recoveryKeyframe) and a turn to its heading, so the camera sees what it
// saw; still LOST the mission's timeout after that, the mission ends (SPEC section 8: never wander
// blind). Thin glue: the algorithms are in mapping/, navigation/ and mission/.
//
// Before the map exists (a start facing far walls has too few keypoints with depth), the robot
// looks around: it turns in place in steps of kLookStep, holding still kLookPause between them, for
// at most two turns. The SLAM's world is the camera frame where tracking started, so that frame's
// base pose in the map is the start pose moved by the wheel odometry up to that frame's stamp
// (interpolated in a short history: the robot may have been turning).
#include <array>
#include <cmath>
#include <atomic>
#include <span>
#include <cstdint>
#include <memory>

#include "drivers/sensors/ScanInput.hpp"
#include "firmware_app/navigation/Recovery.hpp"
#include "firmware_app/mission/RouteFollower.hpp"
#include "firmware_app/tasks/CameraInputTask.hpp"
#include "firmware_app/tasks/MapFrame.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "firmware_app/tasks/OdometryHistory.hpp"
#include "firmware_app/tasks/TrackingTask.hpp"
#include "realtime/queues/Mailbox.hpp"
#include "realtime/time/Clock.hpp"

namespace explorb::app {

// State.msg's mission states.
enum class MissionState : std::uint8_t { Idle = 0, Exploring = 1, Recovering = 3, Done = 5, Stopped = 6, Fault = 7 };
enum class MissionEnd : std::uint8_t { None, RouteDone, TrackingLost, SimulatorLost, Stopped };
[[nodiscard]] const char* toString(MissionEnd e) noexcept;

struct MissionStatus {
  rt::Nanos stamp{0};  // mission clock
  MissionState state{MissionState::Idle};
  mapping::Pose2 base;  // base_link in map (from the SLAM)
  double v{0}, w{0};    // commanded
  int waypoint{0}, waypoints{0}, reached{0}, skipped{0};
};

class NavigationTask final : public rt::Runnable {
 public:
  static constexpr double kLookStep = 0.52, kLookPause = 1.5, kLookSpeed = 0.3;  // rad, s, rad/s
  // SPEC section 8: the robot stops within kStopWithinS of the last camera frame or lidar scan. A
  // stream is stale once its newest stamp is older than kStaleS; navigation notices at its next run
  // and motor_control sends the zero a period later (Deployment checks the sum against the table).
  // A stamp more than kAheadS ahead of the mission clock is not fresh either (a wrong clock; rt/clock
  // at 100 Hz trails the simulator's stamps by a sample or two).
  static constexpr double kStopWithinS = 0.2, kStaleS = 0.14, kAheadS = 0.05;

  // `follower` null: mission.mode none, the base is held still. `origins`: origin() is published
  // there once tracking started. `obstacles`: camera_input's depth obstacles (null: none).
  NavigationTask(TrackingTask& tracking, sensors::ScanInput* scans, const rt::Clock& clock, MotorControlTask& motor,
                 std::unique_ptr<mission::RouteFollower> follower, const mapping::Pose2& start, double lostTimeoutS,
                 rt::Mailbox<mapping::Pose2>* origins = nullptr, DepthObstacleQueue* obstacles = nullptr)
      : tracking_(tracking),
        scans_(scans),
        clock_(clock),
        motor_(motor),
        follower_(std::move(follower)),
        start_(start),
        recovery_(navigation::RecoveryOptions{.wait = lostTimeoutS}),
        origins_(origins),
        obstacles_(obstacles) {}
  void run(const rt::TaskContext& ctx) noexcept override;

  // Any thread.
  void requestStop(MissionEnd why) noexcept {
    stopRequest_.store(static_cast<std::uint8_t>(why), std::memory_order_relaxed);
  }
  [[nodiscard]] MissionEnd ended() const noexcept {
    return static_cast<MissionEnd>(end_.load(std::memory_order_acquire));
  }
  [[nodiscard]] bool status(MissionStatus& out) noexcept { return status_.take(out); }  // one reader (telemetry)
  // base_link in the map at the SLAM's origin (the start pose until tracking started), after the workers stopped.
  [[nodiscard]] const mapping::Pose2& origin() const noexcept { return origin_; }
  // Any thread: the origin once tracking started (it is set once), false before.
  [[nodiscard]] bool originKnown(mapping::Pose2& out) const noexcept {
    if (!originSet_.load(std::memory_order_acquire)) return false;
    out = origin_;
    return true;
  }
  [[nodiscard]] int waypoint() const noexcept { return waypoint_.load(std::memory_order_relaxed); }  // any thread
  [[nodiscard]] int waypoints() const noexcept {
    return follower_ != nullptr ? static_cast<int>(follower_->route().size()) : 0;
  }
  [[nodiscard]] const mission::RouteFollower* follower() const noexcept {
    return follower_.get();
  }  // after the workers stopped
  // The route's events (waypoints reached, skipped, nudged), after the workers stopped.
  [[nodiscard]] std::span<const mission::Event> events() const noexcept { return {log_.data(), events_}; }
  static constexpr std::size_t kMaxEvents = 256;

 private:
  void finish(MissionEnd why) noexcept;
  // Before the first tracked frame: the look-around turn's command; sets origin_ once tracking started.
  mapping::Velocity lookAround(rt::Nanos now) noexcept;
  // camera_input's obstacles of the frame with `stamp` (null: not among the newest, or none).
  [[nodiscard]] const mapping::DepthScan* obstaclesOf(rt::Nanos stamp) const noexcept;
  // While LOST: the recovery's command (`scan`: null when not fresh); ends the mission when it did not help.
  mapping::Velocity recover(rt::Nanos now, const mapping::Scan* scan) noexcept;

  TrackingTask& tracking_;
  sensors::ScanInput* scans_;
  const rt::Clock& clock_;
  MotorControlTask& motor_;
  std::unique_ptr<mission::RouteFollower> follower_;
  mapping::Pose2 start_, origin_{start_};
  navigation::Recovery recovery_;
  rt::Mailbox<mapping::Pose2>* origins_;  // origin_ for the other tasks, once it is set
  DepthObstacleQueue* obstacles_;
  // The newest frames' obstacles, oldest overwritten: tracking's pose of a frame comes a frame or
  // two after camera_input made its obstacles.
  std::array<DepthObstacles, 8> recent_{};
  std::size_t nextRecent_{0};
  bool initialised_{false}, turning_{false};
  double turnFrom_{0}, turned_{0};
  rt::Nanos pauseUntil_{0};
  OdometryHistory odometry_;  // its first sample: standing still at the start pose
  PoseEstimate pose_;
  sensors::LaserScan scan_;
  bool havePose_{false}, haveScan_{false};
  rt::Nanos lostSince_{-1};
  MissionStatus out_;
  std::array<mission::Event, kMaxEvents> log_{};
  std::size_t events_{0};
  rt::Mailbox<MissionStatus> status_;
  std::atomic<std::uint8_t> stopRequest_{0}, end_{0};
  std::atomic<bool> originSet_{false};
  std::atomic<int> waypoint_{0};
};

}  // namespace explorb::app
