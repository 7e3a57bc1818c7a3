#pragma once
// What the mission tasks (health, navigation, map_snapshot) are wired to in their tests, built by
// hand as firmware_app/topology/Deployment.cpp builds them, and driven by the test:
//   DriveRig: motor_control on an in-process CAN bus with two emulated drives (as in
//     MotorControlTest), time advanced by hand, 10 ms a cycle;
//   IdleSlam: the SLAM's pools and queues and a TrackingTask without a camera (it never publishes
//     a pose; its counters stay at NotInitialized).
#include <atomic>

#include "drivers/can/protocol/Cia301.hpp"
#include "drivers/can/transport/VirtualBus.hpp"
#include "firmware_app/tasks/MotorControlTask.hpp"
#include "firmware_app/tasks/TrackingTask.hpp"
#include "sim_bridge/simulator/drives/DriveBus.hpp"

namespace explorb::app::tasktest {

constexpr rt::Nanos ms(std::int64_t v) { return v * rt::kNanosPerMilli; }

struct DriveRig {
  can::VirtualBus bus;
  can::Transport& masterEnd = bus.connect(1024);
  can::Transport& drivesEnd = bus.connect(1024);
  sim::drives::DriveBus drives{drivesEnd};
  rt::SimClock clock;  // the protocol clock (the mission's, under rt_clock)
  MotorControlTask motor{&masterEnd, can::BaseControllerOptions{}, rt::kNanosPerMilli, &clock};
  bool drivesAnswer{true};  // false: the drives are gone (no frame from them any more)
  DriveRig() {
    for (can::canopen::NodeId n : {1, 2}) (void)drives.add({.node = n, .modeOfOperation = 3});
    (void)drives.step(clock.now());  // boot-up
    (void)masterEnd.send(can::canopen::nmtCommand(can::canopen::NmtCommand::Start, 0));
  }
  [[nodiscard]] rt::Nanos now() const noexcept { return clock.now(); }
  // One motor_control cycle, then the drives for 10 ms.
  void cycle() {
    const rt::Nanos t = clock.now();
    motor.run(rt::TaskContext{t, t});
    for (int k = 1; k <= 10; ++k) {
      if (drivesAnswer) (void)drives.step(t + ms(k));
    }
    (void)clock.advanceTo(t + ms(10));
  }
};

struct IdleSlam {
  slam::RgbdCamera cam;
  MappingPool mappingPool{2};
  MappingQueue toMapping{2}, fromMapping{2};
  std::atomic<bool> interruptMapping{false};
  LoopPool loopPool{2};
  LoopQueue toLoop{2}, fromLoop{2};
  TrackingTask tracking{
      nullptr,
      cam,
      slam::OrbOptions{},
      640,
      480,
      TrackingLinks{mappingPool, toMapping, fromMapping, {}, interruptMapping, loopPool, toLoop, fromLoop, {}, {}},
      nullptr};
};

}  // namespace explorb::app::tasktest
