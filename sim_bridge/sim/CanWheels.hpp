#pragma once
// The robot's wheels as the onboard binary sees them over CAN: two emulated CiA 402 drives (node 1
// left, node 2 right) on a cannelloni UDP link; the base moves at the wheel speeds they reach.
// Replaces rt/cmd_vel when explorb-sim runs with --can-udp. Drive time is simulation time: until
// the onboard binary follows rt/clock (issue 9), run at a real-time factor near 1 so that the
// drives' 100 ms heartbeats stay inside the master's 250 ms timeout.
#include <memory>
#include <string>
#include <variant>

#include "drivers/can/transport/UdpTransport.hpp"
#include "sim_bridge/drives/DriveBus.hpp"
#include "sim_bridge/motion/DiffDrive.hpp"

namespace explorb::sim {

class CanWheels {
 public:
  static std::variant<std::unique_ptr<CanWheels>, std::string> open(const can::UdpConfig& link, const DriveLimits& base);

  void step(rt::Nanos now) noexcept { (void)drives_.step(now); }
  // The base velocity the two wheels give (m/s, rad/s).
  void velocity(double& v, double& w) const noexcept;

 private:
  CanWheels(std::unique_ptr<can::UdpTransport> link, const DriveLimits& base);
  std::unique_ptr<can::UdpTransport> link_;
  drives::DriveBus drives_;
  DriveLimits base_;
};

}  // namespace explorb::sim
