#include "drivers/can/device/DiffBase.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::can {
namespace {

double towards(double current, double target, double maxStep) noexcept {
  return current + std::clamp(target - current, -maxStep, maxStep);
}

// Signed difference of two readings of a wrapping 32-bit counter: exact while the wheel turns
// less than half the counter's range between two readings.
std::int32_t delta(std::int32_t now, std::int32_t before) noexcept {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(now) - static_cast<std::uint32_t>(before));
}

}  // namespace

double DiffBase::countsToMetres(double counts) const noexcept {
  return counts / g_.countsPerRev * M_PI * g_.wheelDiameter;
}
double DiffBase::metresToCounts(double metres) const noexcept {
  return metres / (M_PI * g_.wheelDiameter) * g_.countsPerRev;
}

WheelTargets DiffBase::command(double v, double w, double dt) noexcept {
  if (!std::isfinite(v) || !std::isfinite(w)) v = w = 0;  // never drive on a NaN
  v = std::clamp(v, -g_.maxLinear, g_.maxLinear);
  w = std::clamp(w, -g_.maxAngular, g_.maxAngular);
  v_ = towards(v_, v, g_.linearAccel * dt);
  w_ = towards(w_, w, g_.angularAccel * dt);
  const double left = metresToCounts(v_ - w_ * g_.wheelSeparation / 2);
  const double right = metresToCounts(v_ + w_ * g_.wheelSeparation / 2);
  return {static_cast<std::int32_t>(std::lround(left)),
          static_cast<std::int32_t>(std::lround(g_.rightWheelInverted ? -right : right))};
}

void DiffBase::updateOdometry(std::int32_t leftCounts, std::int32_t rightCounts, double dt) noexcept {
  if (!haveCounts_) {
    haveCounts_ = true;
    lastLeft_ = leftCounts;
    lastRight_ = rightCounts;
    return;
  }
  const double dl = countsToMetres(delta(leftCounts, lastLeft_));
  double dr = countsToMetres(delta(rightCounts, lastRight_));
  if (g_.rightWheelInverted) dr = -dr;
  lastLeft_ = leftCounts;
  lastRight_ = rightCounts;
  const double ds = (dl + dr) / 2, dyaw = (dr - dl) / g_.wheelSeparation;
  // Midpoint integration: exact for arcs to second order, plenty at 100 Hz.
  const double mid = odom_.yaw + dyaw / 2;
  odom_.x += ds * std::cos(mid);
  odom_.y += ds * std::sin(mid);
  odom_.yaw = std::remainder(odom_.yaw + dyaw, 2 * M_PI);
  if (dt > 0) {
    odom_.v = ds / dt;
    odom_.w = dyaw / dt;
  }
}

}  // namespace explorb::can
