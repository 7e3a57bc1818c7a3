#include "drivers/can/transport/VirtualBus.hpp"

#include "realtime/time/Clock.hpp"

namespace explorb::can {

VirtualBus::Endpoint& VirtualBus::connect(std::size_t queueCapacity) {
  endpoints_.push_back(std::unique_ptr<Endpoint>(new Endpoint(*this, queueCapacity)));
  return *endpoints_.back();
}

void VirtualBus::Endpoint::deliver(const CanFrame& frame) noexcept {
  if (!rx_.try_push(frame)) {
    lost_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  wake_.notify();
}

bool VirtualBus::Endpoint::send(const CanFrame& frame) noexcept {
  const BusState s = state_.load();
  if (s == BusState::BusOff || s == BusState::Down || frame.len > kMaxDataLength) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  for (const auto& e : bus_.endpoints_) {
    if (e.get() != this) e->deliver(frame);
  }
  sent_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

bool VirtualBus::Endpoint::receive(CanFrame& out, rt::Nanos timeout) noexcept {
  const rt::Nanos deadline = timeout > 0 ? rt::monotonicNow() + timeout : 0;
  while (!rx_.try_pop(out)) {
    if (timeout <= 0 || rt::monotonicNow() >= deadline) return false;
    (void)wake_.waitUntil(deadline);
  }
  received_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

TransportStatus VirtualBus::Endpoint::status() const noexcept {
  TransportStatus s;
  s.state = state_.load();
  s.sent = sent_.load(std::memory_order_relaxed);
  s.received = received_.load(std::memory_order_relaxed);
  s.sendDropped = dropped_.load(std::memory_order_relaxed);
  s.lost = lost_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace explorb::can
