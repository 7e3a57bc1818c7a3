#pragma once
// The counters every transport keeps: written by the thread that owns the transport, read by
// anyone (telemetry) without locks.
#include <atomic>

#include "drivers/can/transport/Transport.hpp"

namespace explorb::can::detail {

struct Counters {
  std::atomic<BusState> state{BusState::Active};
  std::atomic<std::uint64_t> sent{0}, received{0}, sendDropped{0}, errorFrames{0}, malformed{0}, lost{0};

  static void bump(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) noexcept {
    c.fetch_add(n, std::memory_order_relaxed);
  }
  [[nodiscard]] TransportStatus snapshot() const noexcept {
    TransportStatus s;
    s.state = state.load(std::memory_order_relaxed);
    s.sent = sent.load(std::memory_order_relaxed);
    s.received = received.load(std::memory_order_relaxed);
    s.sendDropped = sendDropped.load(std::memory_order_relaxed);
    s.errorFrames = errorFrames.load(std::memory_order_relaxed);
    s.malformed = malformed.load(std::memory_order_relaxed);
    s.lost = lost.load(std::memory_order_relaxed);
    return s;
  }
};

}  // namespace explorb::can::detail
