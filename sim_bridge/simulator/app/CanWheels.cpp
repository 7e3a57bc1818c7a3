#include "sim_bridge/simulator/app/CanWheels.hpp"

namespace explorb::sim {

std::variant<std::unique_ptr<CanWheels>, std::string> CanWheels::open(const can::UdpConfig& link,
                                                                      const DriveLimits& base) {
  auto t = can::UdpTransport::open(link);
  if (auto* e = std::get_if<std::string>(&t)) return *e;
  return std::unique_ptr<CanWheels>(new CanWheels(std::move(std::get<0>(t)), base));
}

CanWheels::CanWheels(std::unique_ptr<can::UdpTransport> link, const DriveLimits& base)
    : link_(std::move(link)), drives_(*link_), base_(base) {
  (void)drives_.add({.node = 1});
  (void)drives_.add({.node = 2});
}

void CanWheels::step(rt::Nanos now) noexcept {
  const std::uint64_t before = drives_.counters().framesIn;
  (void)drives_.step(now);
  if (drives_.counters().framesIn != before) lastHeard_ = WallClock::now();
}

void CanWheels::travel(double& left, double& right) noexcept {
  const double r = base_.wheelDiameter / 2;
  const double l = drives_.drive(1)->wheelAngle(), rr = drives_.drive(2)->wheelAngle();
  left = r * (l - leftAngle_);
  right = r * (rr - rightAngle_);
  leftAngle_ = l;
  rightAngle_ = rr;
}

bool CanWheels::targetsZero() const noexcept {
  return drives_.drive(1)->targetVelocity() == 0 && drives_.drive(2)->targetVelocity() == 0;
}

std::uint64_t CanWheels::commLossStops() const noexcept {
  return drives_.drive(1)->counters().commLoss + drives_.drive(2)->counters().commLoss;
}

}  // namespace explorb::sim
