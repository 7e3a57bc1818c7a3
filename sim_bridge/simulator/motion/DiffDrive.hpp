#pragma once
// Differential-drive kinematics of the Kobuki-class base (SPEC section 6) with velocity and
// acceleration limits, and collisions: a step that would bring the footprint into the world's
// geometry is not taken, the robot stops (linear velocity 0) and `bumped` is reported, as a
// bumper would. Turning in place is always possible (the footprint is a circle).
#include "sim_bridge/simulator/motion/Collider.hpp"
#include "sim_bridge/simulator/world/BasePose.hpp"

namespace explorb::sim {

struct DriveLimits {
  double maxLinear{0.2};     // m/s
  double maxAngular{0.5};    // rad/s
  double linearAccel{0.7};   // m/s^2
  double angularAccel{0.7};  // rad/s^2
  double footprintRadius{0.15};
  double wheelSeparation{0.230};
  double wheelDiameter{0.070};
};

struct DriveState {
  BasePose pose;
  double v{0}, w{0};   // current velocities, m/s and rad/s
  bool bumped{false};  // the last step was blocked
};

class DiffDrive {
 public:
  DiffDrive(const Collider& collider, DriveLimits limits, BasePose start) : collider_(collider), limits_(limits) {
    state_.pose = start;
  }
  // Advances by dt seconds towards the commanded velocities (the base's own limits and ramps).
  void step(double vCmd, double wCmd, double dt);
  // Advances by dt seconds as the wheels rolled (m each, no slip): with emulated drives their motor
  // model is the dynamics, and the base goes exactly where its encoders say (what it cannot go
  // for a wall is the one slip: the wheels spin, the footprint stays outside).
  void roll(double left, double right, double dt);
  [[nodiscard]] const DriveState& state() const noexcept { return state_; }
  // Wheel angular velocities (rad/s) for the current v, w: what the emulated drives report.
  [[nodiscard]] double leftWheel() const noexcept;
  [[nodiscard]] double rightWheel() const noexcept;

 private:
  void move(double dt);  // along the arc of state_.v, state_.w; blocked by the world
  const Collider& collider_;
  DriveLimits limits_;
  DriveState state_;
};

}  // namespace explorb::sim
