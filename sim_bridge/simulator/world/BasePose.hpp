#pragma once
namespace explorb::sim {

// The robot base on the floor: position in the world (m) and heading (rad, counter-clockwise from +x).
struct BasePose {
  double x{0}, y{0}, yaw{0};
};

}  // namespace explorb::sim
