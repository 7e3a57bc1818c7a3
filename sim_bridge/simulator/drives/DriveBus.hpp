#pragma once
// Several emulated drives on one CAN transport (SocketCAN, cannelloni UDP or the in-process
// VirtualBus): what the simulator runs in place of the robot's two wheel drives. step(now) takes
// every frame the transport has (without waiting), hands each to every drive, polls the drives
// and sends what they produced. Drives do not see each other's frames (they never react to them).
// Fixed capacity, set up before the first step; step allocates nothing and never blocks.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "drivers/can/transport/Transport.hpp"
#include "sim_bridge/simulator/drives/EmulatedDrive.hpp"

namespace explorb::sim::drives {

struct DriveBusCounters {
  std::uint64_t framesIn{0};        // frames received from the transport
  std::uint64_t framesOut{0};       // frames the transport accepted
  std::uint64_t sendDropped{0};     // frames the transport refused
  std::uint64_t bufferOverflow{0};  // frames a drive produced beyond its FrameBuffer
};

class DriveBus {
 public:
  static constexpr std::size_t kMaxDrives = 8;
  // Frames taken per step: a flood cannot starve the drives' polls (step returns `now` then).
  static constexpr std::size_t kMaxFramesPerStep = 1024;

  explicit DriveBus(can::Transport& transport) noexcept : transport_(transport) {}
  DriveBus(const DriveBus&) = delete;
  DriveBus& operator=(const DriveBus&) = delete;

  // Set-up: a drive on this bus. nullptr when the bus is full, the node id is not 1..127 or taken.
  EmulatedDrive* add(const DriveParams& params, rt::Nanos start = 0) noexcept;
  [[nodiscard]] EmulatedDrive* drive(can::canopen::NodeId node) noexcept;
  [[nodiscard]] const EmulatedDrive* drive(can::canopen::NodeId node) const noexcept;
  [[nodiscard]] std::size_t size() const noexcept { return count_; }

  // Receives, delivers, polls, sends. Returns when to step again at the latest (rt::kNever: only
  // when frames arrive).
  rt::Nanos step(rt::Nanos now) noexcept;
  [[nodiscard]] const DriveBusCounters& counters() const noexcept { return counters_; }

 private:
  void flush() noexcept;

  can::Transport& transport_;
  std::array<std::optional<EmulatedDrive>, kMaxDrives> drives_{};
  std::size_t count_{0};
  FrameBuffer out_;
  std::uint64_t overflowSeen_{0};
  DriveBusCounters counters_;
};

}  // namespace explorb::sim::drives
