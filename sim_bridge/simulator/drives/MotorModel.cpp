#include "sim_bridge/simulator/drives/MotorModel.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::sim::drives {

void MotorModel::move(double counts) noexcept {
  fraction_ += counts;
  const double whole = std::floor(fraction_);
  whole_ += static_cast<std::int64_t>(whole);
  fraction_ -= whole;
}

void MotorModel::follow(double dt, double target, double acceleration) noexcept {
  if (dt <= 0) return;
  if (acceleration <= 0) {  // no acceleration allowed: the velocity holds
    move(velocity_ * dt);
    return;
  }
  // Phase 1: far from the target the first-order response would exceed the limit: a ramp.
  const double error = target - velocity_;
  const double band = acceleration * timeConstant_;  // |error| below which (target - v) / tau <= limit
  if (std::abs(error) > band) {
    const double sign = error > 0 ? 1.0 : -1.0;
    const double t = std::min(dt, (std::abs(error) - band) / acceleration);
    move(velocity_ * t + 0.5 * sign * acceleration * t * t);
    velocity_ += sign * acceleration * t;
    dt -= t;
  }
  if (dt <= 0) return;
  // Phase 2: inside the band, the exponential approach (its acceleration only falls from here).
  if (timeConstant_ <= 0) {
    velocity_ = target;
    move(target * dt);
    return;
  }
  const double e = target - velocity_;
  const double k = std::exp(-dt / timeConstant_);
  move(target * dt - e * timeConstant_ * (1 - k));
  velocity_ = target - e * k;
}

void MotorModel::stop(double dt, double deceleration) noexcept {
  if (dt <= 0 || velocity_ == 0) return;
  if (deceleration <= 0) {
    move(velocity_ * dt);
    return;
  }
  const double tStop = std::abs(velocity_) / deceleration;
  if (dt >= tStop) {
    move(0.5 * velocity_ * tStop);
    velocity_ = 0;
    return;
  }
  const double sign = velocity_ > 0 ? 1.0 : -1.0;
  move(velocity_ * dt - 0.5 * sign * deceleration * dt * dt);
  velocity_ -= sign * deceleration * dt;
}

double MotorModel::timeToStop(double deceleration) const noexcept {
  if (velocity_ == 0) return 0;
  if (deceleration <= 0) return HUGE_VAL;
  return std::abs(velocity_) / deceleration;
}

}  // namespace explorb::sim::drives
