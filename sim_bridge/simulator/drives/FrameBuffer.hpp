#pragma once
// The drives' output frames: the same fixed buffer as the master's (drivers/can/FrameBuffer.hpp).
#include "drivers/can/FrameBuffer.hpp"

namespace explorb::sim::drives {

using FrameBuffer = can::FrameBuffer;

}  // namespace explorb::sim::drives
