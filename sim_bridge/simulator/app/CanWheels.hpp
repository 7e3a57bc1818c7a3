#pragma once
// The robot's wheels as the onboard binary sees them over CAN: two emulated CiA 402 drives (node 1
// left, node 2 right) on a cannelloni UDP link; the base rolls as far as they turn (no slip).
// Replaces rt/cmd_vel when explorb-sim runs with --can-udp. Drive time is simulation time, the
// time the onboard binary's CAN protocol runs on when it follows rt/clock: the drives' 100 ms
// heartbeats and their 250 ms communication-loss watchdog (a quick stop when neither RPDO1 nor
// SYNC came) then hold at any --rtf.
// lastHeard() is in wall time, for the run's robot-loss check: a master that went away sends
// nothing, whatever the simulation's pace.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "drivers/can/transport/UdpTransport.hpp"
#include "sim_bridge/simulator/drives/DriveBus.hpp"
#include "sim_bridge/simulator/motion/DiffDrive.hpp"

namespace explorb::sim {

class CanWheels {
 public:
  using WallClock = std::chrono::steady_clock;

  static std::variant<std::unique_ptr<CanWheels>, std::string> open(const can::UdpConfig& link,
                                                                    const DriveLimits& base);

  // Takes the master's frames and runs the drives to `now` (sim time).
  void step(rt::Nanos now) noexcept;
  // How far each wheel rolled (m) since the last call.
  void travel(double& left, double& right) noexcept;
  // The wall time of the last step that received a frame from the master; nullopt until the first.
  [[nodiscard]] std::optional<WallClock::time_point> lastHeard() const noexcept { return lastHeard_; }
  [[nodiscard]] const drives::DriveBusCounters& counters() const noexcept { return drives_.counters(); }
  // Both drives' target velocities (the master's RPDO1) are zero.
  [[nodiscard]] bool targetsZero() const noexcept;
  // Quick stops of both drives for want of the master's RPDO1 and SYNC.
  [[nodiscard]] std::uint64_t commLossStops() const noexcept;

 private:
  CanWheels(std::unique_ptr<can::UdpTransport> link, const DriveLimits& base);
  std::unique_ptr<can::UdpTransport> link_;
  drives::DriveBus drives_;
  DriveLimits base_;
  double leftAngle_{0}, rightAngle_{0};  // rad, at the last travel()
  std::optional<WallClock::time_point> lastHeard_;
};

}  // namespace explorb::sim
