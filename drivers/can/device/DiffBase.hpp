#pragma once
// The differential base over its two wheel drives: (v, omega) commands limited and ramped
// (SPEC section 6: 0.2 m/s, 0.5 rad/s, 0.7 m/s^2 and rad/s^2) into wheel target velocities in
// drive units (encoder counts/s), and wheel odometry integrated from the drives' position counts,
// exact across the 32-bit counters' wrap-around. Pure; dt and counts are given by the caller.
#include <cstdint>

namespace explorb::can {

struct BaseGeometry {
  double wheelSeparation{0.230};  // m
  double wheelDiameter{0.070};    // m
  double countsPerRev{4096};      // encoder counts per wheel revolution (drive units)
  double maxLinear{0.2}, maxAngular{0.5};
  double linearAccel{0.7}, angularAccel{0.7};
  bool rightWheelInverted{false};  // a mirrored motor: its positive direction drives backwards
};

struct WheelTargets {
  std::int32_t left{0}, right{0};  // counts/s
};

struct Odometry {
  double x{0}, y{0}, yaw{0};  // m, rad, in the odom frame (start = origin)
  double v{0}, w{0};          // m/s, rad/s over the last update
};

class DiffBase {
 public:
  explicit DiffBase(const BaseGeometry& g) noexcept : g_(g) {}

  // Ramps the current command towards (v, w) over dt seconds and returns the wheel targets.
  [[nodiscard]] WheelTargets command(double v, double w, double dt) noexcept;
  // Forgets the ramp (after a quick stop the drives stood still; start again from zero).
  void resetRamp() noexcept { v_ = w_ = 0; }
  [[nodiscard]] double rampedV() const noexcept { return v_; }
  [[nodiscard]] double rampedW() const noexcept { return w_; }

  // Integrates the wheels' position counts (the first call only sets the reference).
  void updateOdometry(std::int32_t leftCounts, std::int32_t rightCounts, double dt) noexcept;
  [[nodiscard]] const Odometry& odometry() const noexcept { return odom_; }

  // Conversions, for tests and telemetry.
  [[nodiscard]] double countsToMetres(double counts) const noexcept;
  [[nodiscard]] double metresToCounts(double metres) const noexcept;

 private:
  BaseGeometry g_;
  double v_{0}, w_{0};
  bool haveCounts_{false};
  std::int32_t lastLeft_{0}, lastRight_{0};
  Odometry odom_;
};

}  // namespace explorb::can
