#pragma once
// The transport layer of drivers/can (SPEC section 4): frames onto and off one bus, nothing else.
// Three implementations: SocketCAN (the robot), UDP in the cannelloni wire format (machines without
// SocketCAN, bridges to a real bus), and an in-process virtual bus (unit tests of the layers above).
//
// Rules for every implementation: send() and receive() never allocate; send() never blocks (a full
// queue is a counted drop); receive() waits at most its timeout; the bus's health is reported in
// status() (error frames decoded, bus-off and interface-down detected) instead of being handed up
// as frames; malformed input is counted and dropped.
#include <cstdint>

#include "drivers/can/CanFrame.hpp"
#include "realtime/time/Time.hpp"

namespace explorb::can {

enum class BusState : std::uint8_t {
  Active,        // normal
  ErrorWarning,  // error counters above 96
  ErrorPassive,  // above 127: the controller no longer sends active error flags
  BusOff,        // above 255: the controller is off the bus until restarted
  Down,          // the interface (or the UDP peer's socket) is down
};

[[nodiscard]] const char* toString(BusState s) noexcept;

struct TransportStatus {
  BusState state{BusState::Active};
  std::uint64_t sent{0};
  std::uint64_t received{0};
  std::uint64_t sendDropped{0};  // send() refused: queue full, interface down
  std::uint64_t errorFrames{0};  // error reports from the controller
  std::uint64_t malformed{0};    // input that was not a valid frame (dropped)
  std::uint64_t lost{0};         // frames the transport knows it lost on receive (overflow, sequence gaps)
};

class Transport {
 public:
  virtual ~Transport() = default;
  // Queues a frame for the bus; false when it was dropped (counted).
  virtual bool send(const CanFrame& frame) noexcept = 0;
  // The next data frame, waiting up to `timeout` (0: only what is there). False when none came.
  virtual bool receive(CanFrame& out, rt::Nanos timeout) noexcept = 0;
  [[nodiscard]] virtual TransportStatus status() const noexcept = 0;
};

}  // namespace explorb::can
