#pragma once
// An in-process CAN bus for unit tests of the protocol and device layers: every frame one
// endpoint sends is delivered to every other endpoint, in order, through lock-free queues (the
// sending thread never blocks; a full receive queue drops and counts). Endpoints are created at
// set-up; send and receive allocate nothing. A test double: the integration tier uses SocketCAN or UDP.
#include <atomic>
#include <memory>
#include <vector>

#include "drivers/can/transport/Transport.hpp"
#include "realtime/queues/MpmcQueue.hpp"
#include "realtime/sched/WakeEvent.hpp"

namespace explorb::can {

class VirtualBus {
 public:
  class Endpoint final : public Transport {
   public:
    bool send(const CanFrame& frame) noexcept override;
    bool receive(CanFrame& out, rt::Nanos timeout) noexcept override;
    [[nodiscard]] TransportStatus status() const noexcept override;
    // Test hook: the bus state this endpoint reports (e.g. BusOff) and whether it still sends.
    void setState(BusState s) noexcept { state_.store(s); }

   private:
    friend class VirtualBus;
    Endpoint(VirtualBus& bus, std::size_t queueCapacity) : bus_(bus), rx_(queueCapacity) {}
    void deliver(const CanFrame& frame) noexcept;

    VirtualBus& bus_;
    rt::MpmcQueue<CanFrame> rx_;
    rt::WakeEvent wake_;
    std::atomic<BusState> state_{BusState::Active};
    std::atomic<std::uint64_t> sent_{0}, received_{0}, dropped_{0}, lost_{0};
  };

  // Set-up only (not thread-safe against concurrent sends): an endpoint owned by the bus.
  Endpoint& connect(std::size_t queueCapacity = 256);

 private:
  std::vector<std::unique_ptr<Endpoint>> endpoints_;
};

}  // namespace explorb::can
