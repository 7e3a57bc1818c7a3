#pragma once
// The mechanics behind an emulated wheel drive, in encoder counts: a velocity loop with a
// first-order response (time constant tau) whose acceleration is limited, and a ramp to standstill
// (quick stop, or a disabled motor coasting down). Both are integrated in closed form, so the
// result does not depend on how often the model is advanced. The position is kept unwrapped
// (int64 whole counts + a fraction in [0, 1)); the CANopen object 0x6064 is its low 32 bits.
#include <cstdint>

namespace explorb::sim::drives {

class MotorModel {
 public:
  MotorModel(double timeConstant, std::int64_t initialPosition) noexcept
      : timeConstant_(timeConstant > 0 ? timeConstant : 0), whole_(initialPosition) {}

  // Advances dt seconds towards `target` (counts/s): dv/dt = clamp((target - v) / tau, +-acceleration).
  void follow(double dt, double target, double acceleration) noexcept;
  // Advances dt seconds decelerating towards 0 at `deceleration` (counts/s^2); stays at 0.
  void stop(double dt, double deceleration) noexcept;

  [[nodiscard]] double velocity() const noexcept { return velocity_; }     // counts/s
  [[nodiscard]] std::int64_t position() const noexcept { return whole_; }  // whole counts, unwrapped
  [[nodiscard]] double exactPosition() const noexcept { return static_cast<double>(whole_) + fraction_; }
  // 0x6064: the low 32 bits, two's complement.
  [[nodiscard]] std::int32_t positionActual() const noexcept {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::uint64_t>(whole_)));
  }
  // Seconds until a stop() at `deceleration` reaches standstill.
  [[nodiscard]] double timeToStop(double deceleration) const noexcept;

 private:
  void move(double counts) noexcept;

  double timeConstant_;
  double velocity_{0};
  std::int64_t whole_;
  double fraction_{0};
};

}  // namespace explorb::sim::drives
