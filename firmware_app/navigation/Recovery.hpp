#pragma once
// What the robot does while tracking is lost (SPEC section 5's recovery, on the wheel odometry's
// dead reckoning): a half turn in place, then a detour to the recovery keyframe (the one near the
// last tracked pose that sees the most map points) and a turn to its heading, then it waits for
// tracking; it has failed when that wait outlasts `wait`.
//
// The half turn goes on in the direction the robot was turning when it was lost: the view it was
// turning towards is the one its path wanted, and the sector without texture or depth it lost the
// map in lies behind it. Turning back brings the old map into view at once, but then the path
// turns the robot into the same sector again, and again (a blank wall before a corner).
//
// A plain state machine: no allocation, no clock of its own (t in seconds, any monotonic clock).
#include <cstdint>

#include "firmware_app/navigation/GoalDriver.hpp"

namespace explorb::navigation {

using mapping::Pose2;
using mapping::Scan;
using mapping::Velocity;

struct RecoveryOptions {
  double turn{3.14159265358979};  // rad: the SPEC's 180 deg
  double speed{0.4};              // rad/s, in place
  double approach{30};            // s to reach the keyframe
  double heading{0.1};            // rad: facing the keyframe's heading
  double wait{10};                // s still LOST after the rest before the recovery has failed (<= 0: never)
};

class Recovery {
 public:
  enum class Phase : std::uint8_t { Turn, Approach, Face, Wait, Failed };

  explicit Recovery(const RecoveryOptions& o = {}) : o_(o) {}

  // Tracking was just lost at t, the odometry's heading `yaw`, the last command turning at `w` (rad/s).
  void start(double t, double yaw, double w) noexcept;
  // One step: the command. `base`: the dead reckoning in the map; `keyframe`: the recovery
  // keyframe's base pose in the map (null: none); `scan`: null when not fresh. The detour to the
  // keyframe is driven by `driver` (the mission's grid, planner and tracker).
  [[nodiscard]] Velocity step(double t, double yaw, const Pose2& base, const Pose2* keyframe, const Scan* scan,
                              GoalDriver& driver) noexcept;
  [[nodiscard]] Phase phase() const noexcept { return phase_; }
  [[nodiscard]] bool failed() const noexcept { return phase_ == Phase::Failed; }

 private:
  Velocity next(double t, Phase p) noexcept;

  RecoveryOptions o_;
  Phase phase_{Phase::Turn};
  double direction_{1};  // +1 counter-clockwise
  double lastYaw_{0}, turned_{0};
  double phaseSince_{0};
};

}  // namespace explorb::navigation
