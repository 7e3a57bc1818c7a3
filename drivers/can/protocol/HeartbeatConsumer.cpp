#include "drivers/can/protocol/HeartbeatConsumer.hpp"

#include <algorithm>

namespace explorb::can::canopen {

HeartbeatConsumer::HeartbeatConsumer(std::span<const NodeId> nodes, rt::Nanos timeout) noexcept : timeout_(timeout) {
  for (NodeId n : nodes) {
    if (count_ < kMaxNodes && validNode(n)) nodes_[count_++].node = n;
  }
}

NodeHealth* HeartbeatConsumer::find(NodeId node) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (nodes_[i].node == node) return &nodes_[i];
  }
  return nullptr;
}

bool HeartbeatConsumer::onFrame(const CanFrame& f, rt::Nanos now) noexcept {
  const auto hb = parseHeartbeat(f);
  if (!hb) return false;
  NodeHealth* h = find(hb->node);
  if (h == nullptr) return false;
  h->seen = h->alive = true;
  h->lastSeen = now;
  h->state = hb->state;
  if (hb->state == NmtState::BootUp) ++h->bootUps;
  return true;
}

rt::Nanos HeartbeatConsumer::poll(rt::Nanos now) noexcept {
  rt::Nanos next = rt::kNever;
  for (std::size_t i = 0; i < count_; ++i) {
    NodeHealth& h = nodes_[i];
    if (!h.alive) continue;
    if (now - h.lastSeen > timeout_) {
      h.alive = false;
      ++h.losses;
    } else {
      next = std::min(next, h.lastSeen + timeout_ + 1);
    }
  }
  return next;
}

std::optional<NodeHealth> HeartbeatConsumer::health(NodeId node) const noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (nodes_[i].node == node) return nodes_[i];
  }
  return std::nullopt;
}

bool HeartbeatConsumer::allAlive() const noexcept {
  return count_ > 0 && std::all_of(nodes_.begin(), nodes_.begin() + static_cast<std::ptrdiff_t>(count_),
                                   [](const NodeHealth& h) { return h.alive; });
}

}  // namespace explorb::can::canopen
