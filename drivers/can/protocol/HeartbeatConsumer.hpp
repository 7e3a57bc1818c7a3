#pragma once
// Heartbeat consumer (CiA 301): watches the drives' heartbeats (0x700 + id) and declares a node
// lost when none came within its consumer time (SPEC: 250 ms for a 100 ms producer). Clock
// injected; poll(now) returns when the next loss could happen. Fixed capacity, no allocation.
#include <array>
#include <cstddef>
#include <optional>
#include <span>

#include "drivers/can/protocol/Cia301.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::can::canopen {

struct NodeHealth {
  NodeId node{0};
  bool seen{false};   // at least one heartbeat since start
  bool alive{false};  // seen, and the last one within the timeout
  NmtState state{NmtState::BootUp};
  rt::Nanos lastSeen{0};
  std::uint32_t losses{0};   // alive -> lost transitions
  std::uint32_t bootUps{0};  // boot-up messages (a drive that restarted)
};

class HeartbeatConsumer {
 public:
  static constexpr std::size_t kMaxNodes = 8;
  HeartbeatConsumer(std::span<const NodeId> nodes, rt::Nanos timeout) noexcept;

  // True when the frame was a heartbeat of a watched node (and was taken).
  bool onFrame(const CanFrame& f, rt::Nanos now) noexcept;
  // Applies timeouts at `now`; returns the time of the next possible loss (kNever if none can).
  rt::Nanos poll(rt::Nanos now) noexcept;
  // Nullopt for a node not watched.
  [[nodiscard]] std::optional<NodeHealth> health(NodeId node) const noexcept;
  [[nodiscard]] bool allAlive() const noexcept;

 private:
  NodeHealth* find(NodeId node) noexcept;
  std::array<NodeHealth, kMaxNodes> nodes_{};
  std::size_t count_{0};
  rt::Nanos timeout_;
};

}  // namespace explorb::can::canopen
