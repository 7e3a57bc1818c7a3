#pragma once
// SocketCAN: a raw CAN socket on can0/vcan0 (the robot's bus). Non-blocking; receive filters;
// error frames enabled and decoded into the bus state (error-warning, error-passive, bus-off,
// restarted) rather than handed up; interface down (ENETDOWN, POLLERR) reported as BusState::Down.
// On a kernel without AF_CAN (these development machines) open() says so and names the
// alternatives.
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "drivers/can/transport/TransportCounters.hpp"

namespace explorb::can {

struct CanFilter {
  std::uint32_t id{0};
  std::uint32_t mask{0};  // received when (frame.id & mask) == (id & mask)
};

struct SocketCanConfig {
  std::string interface { "can0" };
  std::vector<CanFilter> filters;  // empty: every frame
  bool receiveOwn{false};          // also receive the frames this socket sent (tests)
};

class SocketCanTransport final : public Transport {
 public:
  static std::variant<std::unique_ptr<SocketCanTransport>, std::string> open(const SocketCanConfig& config);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  bool send(const CanFrame& frame) noexcept override;
  bool receive(CanFrame& out, rt::Nanos timeout) noexcept override;
  [[nodiscard]] TransportStatus status() const noexcept override { return counters_.snapshot(); }

 private:
  explicit SocketCanTransport(int fd) : fd_(fd) {}
  void onErrorFrame(const CanFrame& f) noexcept;

  int fd_{-1};
  detail::Counters counters_;
};

}  // namespace explorb::can
