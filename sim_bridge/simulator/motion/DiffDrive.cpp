#include "sim_bridge/simulator/motion/DiffDrive.hpp"

#include <algorithm>
#include <cmath>

namespace explorb::sim {
namespace {

double towards(double current, double target, double maxStep) {
  return current + std::clamp(target - current, -maxStep, maxStep);
}

}  // namespace

void DiffDrive::step(double vCmd, double wCmd, double dt) {
  vCmd = std::clamp(vCmd, -limits_.maxLinear, limits_.maxLinear);
  wCmd = std::clamp(wCmd, -limits_.maxAngular, limits_.maxAngular);
  state_.v = towards(state_.v, vCmd, limits_.linearAccel * dt);
  state_.w = towards(state_.w, wCmd, limits_.angularAccel * dt);
  move(dt);
}

void DiffDrive::roll(double left, double right, double dt) {
  if (dt <= 0) return;
  state_.v = (left + right) / 2 / dt;
  state_.w = (right - left) / limits_.wheelSeparation / dt;
  move(dt);
}

void DiffDrive::move(double dt) {
  BasePose next = state_.pose;
  // Exact integration along the arc (straight line when w is ~0).
  if (std::fabs(state_.w) < 1e-9) {
    next.x += state_.v * dt * std::cos(next.yaw);
    next.y += state_.v * dt * std::sin(next.yaw);
  } else {
    const double r = state_.v / state_.w;
    const double yaw1 = next.yaw + state_.w * dt;
    next.x += r * (std::sin(yaw1) - std::sin(next.yaw));
    next.y -= r * (std::cos(yaw1) - std::cos(next.yaw));
  }
  next.yaw = std::remainder(next.yaw + state_.w * dt, 2 * M_PI);
  state_.bumped = state_.v != 0 && collider_.collides(next.x, next.y, limits_.footprintRadius);
  if (state_.bumped) {
    state_.v = 0;  // blocked: stay, but the rotation (a circle turning in place) still happens
    next.x = state_.pose.x;
    next.y = state_.pose.y;
  }
  state_.pose = next;
}

double DiffDrive::leftWheel() const noexcept {
  return (state_.v - state_.w * limits_.wheelSeparation / 2) / (limits_.wheelDiameter / 2);
}

double DiffDrive::rightWheel() const noexcept {
  return (state_.v + state_.w * limits_.wheelSeparation / 2) / (limits_.wheelDiameter / 2);
}

}  // namespace explorb::sim
