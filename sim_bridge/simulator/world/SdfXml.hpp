#pragma once
// Internal to explorb_sim_world: reading SDF values out of tinyxml2 elements.
#include <tinyxml2.h>

#include <array>
#include <vector>

#include "sim_bridge/simulator/world/Pose.hpp"

namespace explorb::sim::detail {

// The whitespace-separated numbers of `text` (up to the first one that does not parse).
std::vector<double> numbers(const char* text);

// The text of e's first child `name`, or nullptr.
const char* childText(const tinyxml2::XMLElement& e, const char* name);

// e's own <pose> child: "x y z roll pitch yaw" (degrees="true" honoured), or with
// rotation_format="quat_xyzw" "x y z qx qy qz qw"; identity without one (or when malformed).
Pose poseOf(const tinyxml2::XMLElement& e);

// A <visual>'s <material><diffuse> RGB, or `fallback`.
std::array<float, 3> colourOf(const tinyxml2::XMLElement& visual, std::array<float, 3> fallback);

}  // namespace explorb::sim::detail
