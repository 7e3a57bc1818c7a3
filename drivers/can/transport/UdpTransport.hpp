#pragma once
// CAN over UDP in the cannelloni wire format, for machines without SocketCAN (these development
// machines) and to bridge a real bus with the cannelloni tool. One datagram per sent frame (no
// batching delay on the control path); received datagrams may carry many frames. The socket is
// connected to the peer, so only its datagrams are read and a peer that is not there shows as
// BusState::Down (ICMP port unreachable) until its frames arrive again.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>

#include "drivers/can/transport/Cannelloni.hpp"
#include "drivers/can/transport/TransportCounters.hpp"

namespace explorb::can {

struct UdpConfig {
  std::string localAddress{"127.0.0.1"};
  std::uint16_t localPort{20000};
  std::string remoteAddress{"127.0.0.1"};
  std::uint16_t remotePort{20001};
};

class UdpTransport final : public Transport {
 public:
  // The error names the address and the system's reason.
  static std::variant<std::unique_ptr<UdpTransport>, std::string> open(const UdpConfig& config);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  bool send(const CanFrame& frame) noexcept override;
  bool receive(CanFrame& out, rt::Nanos timeout) noexcept override;
  [[nodiscard]] TransportStatus status() const noexcept override { return counters_.snapshot(); }

 private:
  explicit UdpTransport(int fd) : fd_(fd) {}
  bool readDatagram(rt::Nanos timeout) noexcept;

  int fd_{-1};
  std::uint8_t txSequence_{0};
  std::uint8_t rxExpected_{0};
  bool rxSeen_{false};
  // Frames of the last datagram not yet handed out (a 1500-byte datagram holds at most 114).
  std::array<CanFrame, 128> pending_{};
  std::size_t pendingBegin_{0}, pendingEnd_{0};
  detail::Counters counters_;
};

}  // namespace explorb::can
